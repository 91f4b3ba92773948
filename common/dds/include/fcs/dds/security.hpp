// DDS-Security for an FCS participant: the enclave of a keystore made by
// deploy/security/make-keystore.sh (docs/SECURITY.md), checked before any DDS entity
// exists, and the participant properties of Fast DDS's builtin plugins (PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC) that point at it.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fcs::dds {

// keystore: the keystore directory; empty = plain DDS (identity is then ignored).
// identity: the enclave, DIR/enclaves/<identity> (plant, operator, monitor, ...).
struct SecurityOptions {
  std::string keystore;
  std::string identity;
};

// An enclave that cannot be used; the message names the file and what is wrong with it.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files of an enclave, as paths under the keystore.
struct EnclaveFiles {
  std::string identity_ca;     // public/identity_ca.cert.pem
  std::string permissions_ca;  // public/permissions_ca.cert.pem
  std::string certificate;     // enclaves/<identity>/cert.pem
  std::string private_key;     // enclaves/<identity>/key.pem
  std::string governance;      // enclaves/<identity>/governance.p7s
  std::string permissions;     // enclaves/<identity>/permissions.p7s
  std::string identity_crl;    // public/identity_ca.crl.pem: revoked identities (optional: revoke.sh makes it)
};

// Throws SecurityError for an empty keystore or an identity that is not a plain name.
EnclaveFiles enclave_files(const SecurityOptions& options);

// Checks the enclave before any DDS entity exists, so that a bad one is a clear error and not a
// participant Fast DDS refuses with a log line: every file present and readable; the certificates
// parse and are valid now; the identity certificate is signed by the identity CA and does not
// chain to the permissions CA; the key matches the certificate; governance and permissions are
// S/MIME documents signed by the permissions CA itself; the permissions hold a grant for the
// certificate's subject (compared in RFC 2253 order, as Fast DDS does) whose validity covers now;
// with a CRL, it is the identity CA's, not past its next update (Fast DDS would then refuse every
// peer), and does not list this identity. Nothing to check for an empty keystore. Throws
// SecurityError.
void check_enclave(const SecurityOptions& options);

// Adds the DDS-Security properties for the enclave (file: URIs of absolute paths; the CRL when the
// keystore has one, so that every handshake refuses a revoked peer) to `qos`,
// replacing any of the same name; nothing for an empty keystore. Call check_enclave first: Fast
// DDS itself only logs why it refuses a participant.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityOptions& options);

// Who a secure participant is. DDS-Security derives a participant's GUID from its certificate: the
// first 47 bits of the GUID prefix (after a leading 1 bit) are the SHA-256 of the certificate's
// subject, and the authentication handshake refuses a participant whose GUID does not come from
// the certificate it proves it holds. So once a participant has authenticated, its GUID prefix
// tells whose certificate it holds, whatever name it gives itself.
using GuidPrefixBytes = std::array<std::uint8_t, 12>;

// The CN of a subject as the identity token's dds.cert.sn carries it (X509_NAME_oneline form,
// "/O=FCS/CN=plant"), when the GUID prefix comes from that subject; "" otherwise (no CN, a subject
// that does not parse, or a GUID that is not this subject's).
std::string certified_enclave(const GuidPrefixBytes& prefix, const std::string& subject_oneline);

}  // namespace fcs::dds
