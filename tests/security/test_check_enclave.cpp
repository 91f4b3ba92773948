// fcs::dds::check_enclave and apply_security on the keystores of make_test_keystores.sh: every
// good enclave passes; each broken one (a file missing, a directory or garbage in its place, an
// expired or not yet valid certificate, one from a foreign CA, a key of another identity, a
// tampered or foreign signature, one CA for both roles, no grant or an expired one) is a
// SecurityError naming the file. Each test works on its own copy of the keystore.
#include "fcs/dds/security.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

namespace fcs::dds {
namespace {

namespace fs = std::filesystem;

const fs::path kKeystores = FCS_TEST_KEYSTORES;  // make_test_keystores.sh's OUT

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

class CheckEnclave : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("fcs_check_enclave_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(kKeystores / "keystore", keystore(), fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path keystore() const { return dir_ / "keystore"; }
  fs::path file(const std::string& name, const std::string& identity = "operator") const {
    return keystore() / "enclaves" / identity / name;
  }
  SecurityOptions options(const std::string& identity = "operator") const { return {keystore().string(), identity}; }

  // check_enclave throws a SecurityError whose message starts with `path` and contains `what`.
  void expect_error(const fs::path& path, const std::string& what, const std::string& identity = "operator") const {
    try {
      check_enclave(options(identity));
      ADD_FAILURE() << "no SecurityError (expected '" << path.string() << ": ..." << what << "')";
    } catch (const SecurityError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  }

  // Signs `xml` with the keystore's permissions CA, as make-keystore.sh does, into `p7s`.
  void sign(const fs::path& xml, const fs::path& p7s) const {
    const std::string cmd = "openssl smime -sign -text -md sha256 -in '" + xml.string() + "' -out '" + p7s.string() +
                            "' -signer '" + (keystore() / "public/permissions_ca.cert.pem").string() + "' -inkey '" +
                            (keystore() / "private/permissions_ca.key.pem").string() + "' 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }

  fs::path dir_;
};

TEST_F(CheckEnclave, EveryEnclaveOfBothKeystoresPasses) {
  for (const char* ks : {"keystore", "keystore-sign"}) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(kKeystores / ks / "enclaves")) {
      if (!e.is_directory()) continue;
      const SecurityOptions o{(kKeystores / ks).string(), e.path().filename().string()};
      EXPECT_NO_THROW(check_enclave(o)) << o.keystore << " " << o.identity;
      ++n;
    }
    EXPECT_EQ(n, 11) << ks;
  }
}

TEST_F(CheckEnclave, NoKeystoreIsPlainDds) {
  EXPECT_NO_THROW(check_enclave({}));
  EXPECT_NO_THROW(check_enclave({"", "operator"}));
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const auto before = qos.properties().properties().size();  // Fast DDS's own fastdds.physical_data.*
  apply_security(qos, {"", "operator"});
  EXPECT_EQ(qos.properties().properties().size(), before);
}

TEST_F(CheckEnclave, ApplySecurityPointsAtTheEnclave) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.properties().properties().emplace_back("dds.sec.auth.plugin", "stale");
  const auto before = qos.properties().properties().size();
  apply_security(qos, options());
  std::map<std::string, std::string> props;
  for (const auto& p : qos.properties().properties())
    EXPECT_TRUE(props.emplace(p.name(), p.value()).second) << p.name();
  const std::string k = "file://" + fs::absolute(keystore()).lexically_normal().string();
  EXPECT_EQ(props["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.identity_ca"], k + "/public/identity_ca.cert.pem");
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.identity_certificate"], k + "/enclaves/operator/cert.pem");
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.private_key"], k + "/enclaves/operator/key.pem");
  EXPECT_EQ(props["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.permissions_ca"], k + "/public/permissions_ca.cert.pem");
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.governance"], k + "/enclaves/operator/governance.p7s");
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.permissions"], k + "/enclaves/operator/permissions.p7s");
  EXPECT_EQ(props["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(props.size(), before + 8);  // nine, one of them replaced
}

TEST_F(CheckEnclave, BadIdentityNames) {
  for (const char* id : {"", "..", "../operator", "a/b", "x y"}) {
    EXPECT_THROW(check_enclave(options(id)), SecurityError) << id;
    eprosima::fastdds::dds::DomainParticipantQos qos;
    EXPECT_THROW(apply_security(qos, options(id)), SecurityError) << id;
  }
  expect_error(keystore() / "enclaves" / "nobody", "no enclave 'nobody'", "nobody");
}

TEST_F(CheckEnclave, EachMissingFileIsNamed) {
  const fs::path files[] = {keystore() / "public/identity_ca.cert.pem",
                            keystore() / "public/permissions_ca.cert.pem",
                            file("cert.pem"),
                            file("key.pem"),
                            file("governance.p7s"),
                            file("permissions.p7s")};
  for (const fs::path& f : files) {
    const fs::path saved = dir_ / "saved";
    fs::rename(f, saved);
    expect_error(f, "missing");
    fs::rename(saved, f);
  }
  EXPECT_NO_THROW(check_enclave(options()));
}

TEST_F(CheckEnclave, DirectoryInPlaceOfAFile) {
  fs::remove(file("key.pem"));
  fs::create_directory(file("key.pem"));
  expect_error(file("key.pem"), "not a regular file");
}

TEST_F(CheckEnclave, EmptyFile) {
  write(file("governance.p7s"), "");
  expect_error(file("governance.p7s"), "empty");
}

TEST_F(CheckEnclave, TruncatedCertificate) {
  const std::string pem = read(file("cert.pem"));
  write(file("cert.pem"), pem.substr(0, pem.size() / 2));
  expect_error(file("cert.pem"), "not a PEM certificate");
}

TEST_F(CheckEnclave, GarbageCaCertificate) {
  write(keystore() / "public/identity_ca.cert.pem",
        "-----BEGIN CERTIFICATE-----\nbm90IGEgY2VydA==\n-----END CERTIFICATE-----\n");
  expect_error(keystore() / "public/identity_ca.cert.pem", "not a PEM certificate");
}

TEST_F(CheckEnclave, GarbageKey) {
  write(file("key.pem"), "this is no key\n");
  expect_error(file("key.pem"), "not an unencrypted PEM private key");
}

// revoke.sh's CRL: the revoked identity refused at start, naming the CRL; the others pass, and their
// participants get the CRL for their handshakes; a CRL past its next update or of another CA refused.
TEST_F(CheckEnclave, RevokedIdentity) {
  fs::remove_all(keystore());
  fs::copy(kKeystores / "revoked", keystore(), fs::copy_options::recursive);
  expect_error(file("cert.pem"), "revoked on ");
  expect_error(file("cert.pem"), "public/identity_ca.crl.pem");
  EXPECT_NO_THROW(check_enclave(options("actuator_bank")));
  eprosima::fastdds::dds::DomainParticipantQos qos;
  apply_security(qos, options("actuator_bank"));
  const std::string* crl = nullptr;
  for (const auto& p : qos.properties().properties())
    if (p.name() == "dds.sec.auth.builtin.PKI-DH.identity_crl") crl = &p.value();
  ASSERT_NE(crl, nullptr) << "no identity_crl property";
  EXPECT_EQ(*crl, "file://" + fs::absolute(keystore()).lexically_normal().string() + "/public/identity_ca.crl.pem");
}

TEST_F(CheckEnclave, CrlOfAnotherCaOrExpired) {
  const fs::path crl = keystore() / "public/identity_ca.crl.pem";
  const std::string base = "openssl ca -batch -gencrl -config /dev/stdin -out '" + crl.string() + "' ";
  // Signed by the permissions CA, not the identity CA.
  const std::string cnf =
      "printf '[ca]\\ndefault_ca=x\\n[x]\\ndatabase=" + (dir_ / "index.txt").string() + "\\ndefault_md=sha256\\n' | ";
  write(dir_ / "index.txt", "");
  ASSERT_EQ(std::system((cnf + base + "-crldays 1 -cert '" + (keystore() / "public/permissions_ca.cert.pem").string() +
                         "' -keyfile '" + (keystore() / "private/permissions_ca.key.pem").string() + "' 2>/dev/null")
                            .c_str()),
            0);
  expect_error(crl, "not signed by the identity CA", "actuator_bank");
  // The identity CA's, but past its next update (due 1 s after it was made).
  ASSERT_EQ(
      std::system((cnf + base + "-crlsec 1 -cert '" + (keystore() / "public/identity_ca.cert.pem").string() +
                   "' -keyfile '" + (keystore() / "private/identity_ca.key.pem").string() + "' 2>/dev/null && sleep 2")
                      .c_str()),
      0);
  expect_error(crl, "expired on ", "actuator_bank");
}

TEST_F(CheckEnclave, ExpiredCertificate) {
  fs::copy_file(kKeystores / "expired.cert.pem", file("cert.pem"), fs::copy_options::overwrite_existing);
  expect_error(file("cert.pem"), "expired on 2020-01-03T00:00:00Z");
}

TEST_F(CheckEnclave, NotYetValidCertificate) {
  fs::copy_file(kKeystores / "future.cert.pem", file("cert.pem"), fs::copy_options::overwrite_existing);
  expect_error(file("cert.pem"), "not valid yet (not before 2090-01-01T00:00:00Z)");
}

TEST_F(CheckEnclave, IdentityFromAForeignCa) {
  const fs::path foreign = kKeystores / "foreign" / "enclaves" / "operator";
  fs::copy_file(foreign / "cert.pem", file("cert.pem"), fs::copy_options::overwrite_existing);
  fs::copy_file(foreign / "key.pem", file("key.pem"), fs::copy_options::overwrite_existing);
  expect_error(file("cert.pem"), "not signed by the identity CA");
}

TEST_F(CheckEnclave, KeyOfAnotherIdentity) {
  fs::copy_file(file("key.pem", "monitor"), file("key.pem"), fs::copy_options::overwrite_existing);
  expect_error(file("key.pem"), "does not match the certificate");
}

TEST_F(CheckEnclave, TamperedPermissions) {
  std::string p7s = read(file("permissions.p7s"));
  const std::size_t at = p7s.find("<default>DENY");
  ASSERT_NE(at, std::string::npos);
  p7s[at + 9] ^= 0x01;  // one bit of the signed text
  write(file("permissions.p7s"), p7s);
  expect_error(file("permissions.p7s"), "does not verify against the permissions CA");
}

TEST_F(CheckEnclave, TamperedGovernance) {
  std::string p7s = read(file("governance.p7s"));
  const std::size_t at = p7s.find("<enable_join_access_control>true");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 32, "<enable_join_access_control>fals");
  write(file("governance.p7s"), p7s);
  expect_error(file("governance.p7s"), "does not verify against the permissions CA");
}

TEST_F(CheckEnclave, PermissionsOfAForeignCa) {
  fs::copy_file(kKeystores / "foreign/enclaves/operator/permissions.p7s", file("permissions.p7s"),
                fs::copy_options::overwrite_existing);
  expect_error(file("permissions.p7s"), "does not verify against the permissions CA");
}

TEST_F(CheckEnclave, PermissionsSignedByTheIdentityItself) {
  // What a shared CA would allow: the operator signs a permissions document of its own.
  const std::string cmd = "openssl smime -sign -text -md sha256 -in '" + file("permissions.xml").string() + "' -out '" +
                          file("permissions.p7s").string() + "' -signer '" + file("cert.pem").string() + "' -inkey '" +
                          file("key.pem").string() + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  expect_error(file("permissions.p7s"), "does not verify against the permissions CA");
}

TEST_F(CheckEnclave, OneCaForBothRoles) {
  fs::copy_file(keystore() / "public/identity_ca.cert.pem", keystore() / "public/permissions_ca.cert.pem",
                fs::copy_options::overwrite_existing);
  expect_error(file("cert.pem"), "also chains to the permissions CA");
}

TEST_F(CheckEnclave, PermissionsOfAnotherIdentity) {
  fs::copy_file(file("permissions.p7s", "monitor"), file("permissions.p7s"), fs::copy_options::overwrite_existing);
  expect_error(file("permissions.p7s"), "no grant for 'CN=operator,O=FCS'");
}

TEST_F(CheckEnclave, SubjectInTheOtherOrder) {
  // The order `openssl -subj` writes is not the one Fast DDS compares (RFC 2253: last RDN first).
  std::string xml = read(file("permissions.xml"));
  const std::string rfc = "<subject_name>CN=operator,O=FCS</subject_name>";
  const std::size_t at = xml.find(rfc);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, rfc.size(), "<subject_name>O=FCS,CN=operator</subject_name>");
  write(file("permissions.xml"), xml);
  sign(file("permissions.xml"), file("permissions.p7s"));
  expect_error(file("permissions.p7s"), "no grant for 'CN=operator,O=FCS'");
  // Spaces around the attributes are trimmed, as Fast DDS trims them.
  xml.replace(at, rfc.size(), "<subject_name> CN=operator , O=FCS</subject_name>");
  write(file("permissions.xml"), xml);
  sign(file("permissions.xml"), file("permissions.p7s"));
  EXPECT_NO_THROW(check_enclave(options()));
}

TEST_F(CheckEnclave, ExpiredGrant) {
  std::string xml = read(file("permissions.xml"));
  const std::size_t from = xml.find("<not_after>");
  const std::size_t to = xml.find("</not_after>");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos);
  xml.replace(from, to - from, "<not_after>2021-06-01T00:00:00");
  write(file("permissions.xml"), xml);
  sign(file("permissions.xml"), file("permissions.p7s"));
  expect_error(file("permissions.p7s"), "to 2021-06-01T00:00:00");
}

}  // namespace
}  // namespace fcs::dds
