#include "fcs/dds/security.hpp"

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/objects.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <memory>
#include <sstream>
#include <string_view>
#include <vector>

namespace fcs::dds {

namespace {

namespace fs = std::filesystem;

// Owners of OpenSSL objects.
struct OpenSslFree {
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(STACK_OF(X509) * p) const { sk_X509_free(p); }
  void operator()(X509_NAME* p) const { X509_NAME_free(p); }
  void operator()(X509_CRL* p) const { X509_CRL_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, OpenSslFree>;

// The OpenSSL error queue as one line (and the queue emptied).
std::string openssl_errors() {
  std::string s;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    s += (s.empty() ? "" : "; ") + std::string(buf);
  }
  return s.empty() ? std::string("no OpenSSL detail") : s;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) { throw SecurityError(file + ": " + what); }

// A file of the enclave, read whole: present, a regular file, readable, not empty, not huge.
std::string read_file(const std::string& path, const char* what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, std::string("missing (the ") + what + ")");
  if (!fs::is_regular_file(st)) fail(path, std::string("not a regular file (the ") + what + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot be read: ") + std::strerror(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path, std::string("cannot be read: ") + std::strerror(errno));
  constexpr std::size_t kMaxBytes = 1 << 20;  // a certificate or a policy document is a few kB
  if (text.empty()) fail(path, std::string("empty (the ") + what + ")");
  if (text.size() > kMaxBytes) fail(path, "larger than 1 MiB: not a keystore file");
  return text;
}

Owned<BIO> memory_bio(const std::string& text) {
  Owned<BIO> bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) throw SecurityError("OpenSSL cannot allocate a buffer: " + openssl_errors());
  return bio;
}

std::string iso_time(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "(unreadable time)";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// A PEM certificate that Fast DDS's PKI-DH and Access-Permissions accept, valid now.
Owned<X509> load_certificate(const std::string& path, const std::string& text) {
  ERR_clear_error();
  Owned<BIO> bio = memory_bio(text);
  Owned<X509> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(path, "not a PEM certificate (" + openssl_errors() + ")");
  // The signature algorithms Fast DDS 2.9 knows (get_signature_algorithm in PKIDH.cpp, Permissions.cpp).
  const int nid = X509_get_signature_nid(cert.get());
  if (nid != NID_ecdsa_with_SHA256 && nid != NID_sha256WithRSAEncryption && nid != NID_sha1WithRSAEncryption) {
    fail(path, std::string("signed with ") + OBJ_nid2ln(nid) +
                   ", which Fast DDS does not accept (ecdsa-with-SHA256 or sha256WithRSAEncryption)");
  }
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) >= 0) {
    fail(path, "not valid yet (not before " + iso_time(X509_get0_notBefore(cert.get())) + ")");
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) {
    fail(path, "expired on " + iso_time(X509_get0_notAfter(cert.get())));
  }
  return cert;
}

Owned<X509_STORE> store_of(X509* ca) {
  Owned<X509_STORE> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) {
    throw SecurityError("OpenSSL cannot build a certificate store: " + openssl_errors());
  }
  return store;
}

// "" when `cert` chains to `ca` (with PKI-DH's verification flags), else OpenSSL's reason.
std::string chain_error(X509* cert, X509* ca) {
  Owned<X509_STORE> store = store_of(ca);
  Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    throw SecurityError("OpenSSL cannot set up a certificate verification: " + openssl_errors());
  }
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  const bool ok = X509_verify_cert(ctx.get()) == 1;
  const int err = X509_STORE_CTX_get_error(ctx.get());
  ERR_clear_error();
  return ok ? std::string() : std::string(X509_verify_cert_error_string(err));
}

// A key that Fast DDS can load without a password, and the certificate's.
void check_private_key(const std::string& path, const std::string& text, X509* cert, const std::string& cert_path) {
  ERR_clear_error();
  Owned<BIO> bio = memory_bio(text);
  // No password callback that prompts: Fast DDS is given none either.
  pem_password_cb* no_password = [](char*, int, int, void*) { return -1; };
  Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_password, nullptr));
  if (!key) fail(path, "not an unencrypted PEM private key (" + openssl_errors() + ")");
  if (X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    fail(path, "does not match the certificate " + cert_path);
  }
}

// The content of an S/MIME document (PKCS7_TEXT: without its text/plain header, as Fast DDS reads
// it) signed by the permissions CA itself. Fast DDS accepts any signer that chains to that CA; the
// CA's own signature is what make-keystore.sh makes and nothing else can then sign a policy.
std::string signed_content(const std::string& path, const std::string& text, X509* permissions_ca,
                           const std::string& ca_path) {
  ERR_clear_error();
  Owned<BIO> bio = memory_bio(text);
  BIO* detached = nullptr;
  Owned<PKCS7> p7(SMIME_read_PKCS7(bio.get(), &detached));
  Owned<BIO> content(detached);
  if (!p7) fail(path, "not an S/MIME signed document (" + openssl_errors() + ")");
  Owned<X509_STORE> store = store_of(permissions_ca);
  Owned<STACK_OF(X509)> signers(sk_X509_new_null());
  if (!signers || sk_X509_push(signers.get(), permissions_ca) <= 0) {
    throw SecurityError("OpenSSL cannot allocate a certificate list: " + openssl_errors());
  }
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out) throw SecurityError("OpenSSL cannot allocate a buffer: " + openssl_errors());
  if (PKCS7_verify(p7.get(), signers.get(), store.get(), content.get(), out.get(), PKCS7_TEXT | PKCS7_NOINTERN) != 1) {
    fail(path, "its signature does not verify against the permissions CA " + ca_path + " (" + openssl_errors() + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// The subject as Fast DDS prints it for the comparison (PKIDH.cpp): RFC 2253, last RDN first.
std::string subject_rfc2253(X509* cert) {
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out ||
      X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB) < 0) {
    throw SecurityError("OpenSSL cannot print a subject name: " + openssl_errors());
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// ------------------------------------------------------------------ the permissions document

// The permissions are ours and verified before this reads them, so a plain scan for the elements
// Fast DDS's grant matching uses is enough: no attributes on them, no CDATA, the five entities.
std::string without_comments(std::string xml) {
  for (std::size_t at = xml.find("<!--"); at != std::string::npos; at = xml.find("<!--", at)) {
    const std::size_t end = xml.find("-->", at + 4);
    xml.erase(at, end == std::string::npos ? std::string::npos : end + 3 - at);
  }
  return xml;
}

std::string decode_entities(std::string_view s) {
  static constexpr std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool replaced = false;
    for (const auto& [entity, c] : kEntities) {
      if (s.compare(i, entity.size(), entity) == 0) {
        out += c;
        i += entity.size();
        replaced = true;
        break;
      }
    }
    if (!replaced) out += s[i++];
  }
  return out;
}

std::string_view trim(std::string_view s, const char* space = " \t\r\n") {
  const std::size_t b = s.find_first_not_of(space);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(space) - b + 1);
}

// The text of the first <tag>...</tag> in `block`; false when there is none.
bool element_text(std::string_view block, const std::string& tag, std::string& text) {
  const std::size_t open = block.find("<" + tag + ">");
  if (open == std::string_view::npos) return false;
  const std::size_t begin = open + tag.size() + 2;
  const std::size_t close = block.find("</" + tag + ">", begin);
  if (close == std::string_view::npos) return false;
  text = decode_entities(block.substr(begin, close - begin));
  return true;
}

struct GrantEntry {
  std::string subject;
  std::string not_before;
  std::string not_after;
};

std::vector<GrantEntry> grants_of(const std::string& content) {
  const std::string xml = without_comments(content);
  std::vector<GrantEntry> grants;
  for (std::size_t at = xml.find("<grant"); at != std::string::npos; at = xml.find("<grant", at + 1)) {
    const char next = at + 6 < xml.size() ? xml[at + 6] : '\0';
    if (next != ' ' && next != '>' && next != '\t' && next != '\n') continue;
    const std::size_t end = xml.find("</grant>", at);
    const std::string_view block = std::string_view(xml).substr(at, end == std::string::npos ? end : end - at);
    GrantEntry g;
    if (!element_text(block, "subject_name", g.subject)) continue;
    element_text(block, "not_before", g.not_before);
    element_text(block, "not_after", g.not_after);
    grants.push_back(std::move(g));
  }
  return grants;
}

// Fast DDS's comparison (rfc2253_string_compare in Permissions.cpp): the same attributes, split at
// every comma and trimmed of spaces, in the same order.
std::vector<std::string_view> rdns(std::string_view name) {
  std::vector<std::string_view> parts;
  for (std::size_t b = 0;;) {
    const std::size_t c = name.find(',', b);
    parts.push_back(trim(name.substr(b, c == std::string_view::npos ? c : c - b), " "));
    if (c == std::string_view::npos) return parts;
    b = c + 1;
  }
}

// A grant's time as Fast DDS reads it: std::get_time("%Y-%m-%dT%T"), then mktime (local time).
bool grant_time(const std::string& text, std::time_t& t) {
  std::tm tm{};
  std::istringstream in{std::string(trim(text))};
  in >> std::get_time(&tm, "%Y-%m-%dT%T");
  if (in.fail()) return false;
  tm.tm_isdst = -1;
  t = std::mktime(&tm);
  return t != static_cast<std::time_t>(-1);
}

void check_grant(const std::string& path, const std::string& content, X509* cert, const std::string& cert_path) {
  if (content.find("<permissions>") == std::string::npos) {
    fail(path, "verifies, but is no permissions document (no <permissions>)");
  }
  const std::string subject = subject_rfc2253(cert);
  std::string others;
  std::string why_not_now;
  const std::time_t now = std::time(nullptr);
  for (const GrantEntry& g : grants_of(content)) {
    if (rdns(g.subject) != rdns(subject)) {
      others += (others.empty() ? "'" : ", '") + g.subject + "'";
      continue;
    }
    std::time_t from = 0;
    std::time_t until = 0;
    if (!grant_time(g.not_before, from) || !grant_time(g.not_after, until)) {
      fail(path, "the grant for '" + subject + "' has a validity that is not YYYY-MM-DDTHH:MM:SS ('" + g.not_before +
                     "', '" + g.not_after + "')");
    }
    if (from <= now && now <= until) return;
    why_not_now = "the grant for '" + subject + "' is valid from " + g.not_before + " to " + g.not_after +
                  " (local time, as Fast DDS reads it), not now";
  }
  if (!why_not_now.empty()) fail(path, why_not_now);
  fail(path, "no grant for '" + subject + "', the subject of " + cert_path +
                 " in RFC 2253 order (grants for: " + (others.empty() ? std::string("none") : others) + ")");
}

bool plain_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (const char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::string file_uri(const std::string& path) {
  // Fast DDS takes everything after "file://" as the path, with no percent-decoding.
  return "file://" + fs::absolute(path).lexically_normal().string();
}

void set_property(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name,
                  const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  props.emplace_back(name, value);
}

// The keystore's CRL (revoke.sh): the identity CA's, current, and not listing this identity.
void check_revocation(const EnclaveFiles& f, const std::string& text, X509* identity_ca, X509* cert) {
  Owned<BIO> in = memory_bio(text);
  Owned<X509_CRL> crl(PEM_read_bio_X509_CRL(in.get(), nullptr, nullptr, nullptr));
  if (!crl) fail(f.identity_crl, "not a PEM certificate revocation list (" + openssl_errors() + ")");
  EVP_PKEY* ca_key = X509_get0_pubkey(identity_ca);
  if (ca_key == nullptr || X509_CRL_verify(crl.get(), ca_key) != 1) {
    ERR_clear_error();
    fail(f.identity_crl, "not signed by the identity CA " + f.identity_ca);
  }
  const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
  if (next != nullptr && X509_cmp_current_time(next) <= 0) {
    fail(f.identity_crl, "expired on " + iso_time(next) +
                             ": Fast DDS would refuse every peer; renew it (deploy/security/revoke.sh KEYSTORE)");
  }
  X509_REVOKED* revoked = nullptr;
  if (X509_CRL_get0_by_cert(crl.get(), &revoked, cert) == 1) {
    fail(f.certificate,
         "revoked on " + iso_time(X509_REVOKED_get0_revocationDate(revoked)) + " (listed in " + f.identity_crl + ")");
  }
}

}  // namespace

EnclaveFiles enclave_files(const SecurityOptions& options) {
  if (options.keystore.empty()) throw SecurityError("no keystore given");
  if (!plain_name(options.identity)) {
    throw SecurityError("identity '" + options.identity +
                        "': not an enclave name (letters, digits, '_', '-', '.'; e.g. plant, operator)");
  }
  const fs::path k(options.keystore);
  const fs::path e = k / "enclaves" / options.identity;
  return {(k / "public" / "identity_ca.cert.pem").string(),
          (k / "public" / "permissions_ca.cert.pem").string(),
          (e / "cert.pem").string(),
          (e / "key.pem").string(),
          (e / "governance.p7s").string(),
          (e / "permissions.p7s").string(),
          (k / "public" / "identity_ca.crl.pem").string()};
}

void check_enclave(const SecurityOptions& options) {
  if (options.keystore.empty()) return;
  const EnclaveFiles f = enclave_files(options);
  const fs::path enclave = fs::path(f.certificate).parent_path();
  std::error_code ec;
  if (!fs::is_directory(options.keystore, ec)) fail(options.keystore, "no keystore directory there");
  if (!fs::is_directory(enclave, ec)) fail(enclave.string(), "no enclave '" + options.identity + "' in the keystore");
  // Every file first: a missing or unreadable one is reported before any content.
  const std::string identity_ca_text = read_file(f.identity_ca, "identity CA certificate");
  const std::string permissions_ca_text = read_file(f.permissions_ca, "permissions CA certificate");
  const std::string cert_text = read_file(f.certificate, "identity certificate");
  const std::string key_text = read_file(f.private_key, "identity's private key");
  const std::string governance_text = read_file(f.governance, "signed governance");
  const std::string permissions_text = read_file(f.permissions, "signed permissions");

  Owned<X509> identity_ca = load_certificate(f.identity_ca, identity_ca_text);
  Owned<X509> permissions_ca = load_certificate(f.permissions_ca, permissions_ca_text);
  Owned<X509> cert = load_certificate(f.certificate, cert_text);
  const std::string chain = chain_error(cert.get(), identity_ca.get());
  if (!chain.empty()) fail(f.certificate, "not signed by the identity CA " + f.identity_ca + " (" + chain + ")");
  // With one CA for both roles Fast DDS 2.9.1 would take permissions this identity signed itself.
  if (chain_error(cert.get(), permissions_ca.get()).empty()) {
    fail(f.certificate, "also chains to the permissions CA " + f.permissions_ca +
                            ": the identity and permissions CAs must be separate");
  }
  check_private_key(f.private_key, key_text, cert.get(), f.certificate);

  const std::string governance = signed_content(f.governance, governance_text, permissions_ca.get(), f.permissions_ca);
  if (governance.find("<domain_access_rules>") == std::string::npos) {
    fail(f.governance, "verifies, but is no governance document (no <domain_access_rules>)");
  }
  const std::string permissions =
      signed_content(f.permissions, permissions_text, permissions_ca.get(), f.permissions_ca);
  check_grant(f.permissions, permissions, cert.get(), f.certificate);
  if (fs::exists(f.identity_crl, ec))
    check_revocation(f, read_file(f.identity_crl, "identity CRL"), identity_ca.get(), cert.get());
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityOptions& options) {
  if (options.keystore.empty()) return;
  const EnclaveFiles f = enclave_files(options);
  set_property(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  set_property(qos, "dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(f.identity_ca));
  set_property(qos, "dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(f.certificate));
  set_property(qos, "dds.sec.auth.builtin.PKI-DH.private_key", file_uri(f.private_key));
  std::error_code ec;
  if (std::filesystem::exists(f.identity_crl, ec))
    set_property(qos, "dds.sec.auth.builtin.PKI-DH.identity_crl", file_uri(f.identity_crl));
  set_property(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  set_property(qos, "dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(f.permissions_ca));
  set_property(qos, "dds.sec.access.builtin.Access-Permissions.governance", file_uri(f.governance));
  set_property(qos, "dds.sec.access.builtin.Access-Permissions.permissions", file_uri(f.permissions));
  set_property(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string certified_enclave(const GuidPrefixBytes& prefix, const std::string& subject_oneline) {
  // "/O=FCS/CN=plant" -> the name, entry by entry, encoded as openssl req encodes -subj (UTF8String).
  Owned<X509_NAME> name(X509_NAME_new());
  if (!name || subject_oneline.size() < 2 || subject_oneline[0] != '/') return "";
  std::string cn;
  std::size_t at = 1;
  while (at <= subject_oneline.size()) {
    std::size_t end = subject_oneline.find('/', at);
    if (end == std::string::npos) end = subject_oneline.size();
    const std::string entry = subject_oneline.substr(at, end - at);
    const std::size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0) return "";
    const std::string key = entry.substr(0, eq);
    const std::string value = entry.substr(eq + 1);
    if (X509_NAME_add_entry_by_txt(name.get(), key.c_str(), MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0) != 1) {
      ERR_clear_error();
      return "";
    }
    if (key == "CN") cn = value;
    at = end + 1;
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (X509_NAME_digest(name.get(), EVP_sha256(), md, &length) != 1 || length < 6) {
    ERR_clear_error();
    return "";
  }
  // As Fast DDS's PKIDH checks it: bits 1..47 of the prefix are bits 0..46 of the digest.
  md[5] &= 0xFE;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto bits = static_cast<unsigned char>((prefix[i] << 1) | (i < 5 ? prefix[i + 1] >> 7 : 0));
    if ((prefix[0] & 0x80) == 0 || bits != md[i]) return "";
  }
  return cn;
}

}  // namespace fcs::dds
