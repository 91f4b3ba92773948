#!/usr/bin/env bash
# The keystores the security gtests use (ctest fixture security_keystores):
#   OUT/keystore        make-keystore.sh, ENCRYPT
#   OUT/keystore-sign   make-keystore.sh --protection SIGN
#   OUT/foreign         another make-keystore.sh run: CAs of its own, unknown to the others
#   OUT/expired.cert.pem  operator's key certified by OUT/keystore's identity CA, valid two days in 2020
#   OUT/future.cert.pem   the same, valid two days in 2090
#   OUT/revoked         a copy of OUT/keystore whose CRL (revoke.sh) revokes operator
# make_test_keystores.sh MAKE_KEYSTORE FCS_CONFIG OUT
set -euo pipefail
make_keystore=$1 fcs_config=$2 out=$3
mkdir -p "$out"
"$make_keystore" --force --fcs-config "$fcs_config" --days 30 "$out/keystore"
"$make_keystore" --force --fcs-config "$fcs_config" --days 30 --protection SIGN "$out/keystore-sign"
"$make_keystore" --force --fcs-config "$fcs_config" --days 30 "$out/foreign"

# openssl x509 cannot set past dates (3.0); openssl ca can, with a throwaway database.
ca=$(mktemp -d "${TMPDIR:-/tmp}/fcs_expired_ca_XXXXXX")
trap 'rm -rf "$ca"' EXIT
touch "$ca/index.txt"
cat >"$ca/openssl.cnf" <<EOF
[ca]
default_ca = expired
[expired]
database = $ca/index.txt
new_certs_dir = $ca
serial = $ca/serial
default_md = sha256
policy = any
unique_subject = no
x509_extensions = identity_ext
[any]
organizationName = optional
commonName = supplied
[identity_ext]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
[req]
distinguished_name = req_dn
[req_dn]
EOF
openssl rand -hex 16 >"$ca/serial"
ks=$out/keystore
openssl req -new -config "$ca/openssl.cnf" -key "$ks/enclaves/operator/key.pem" -subj "/O=FCS/CN=operator" \
  -out "$ca/operator.csr" 2>/dev/null
# certify NAME START END: the operator's request signed for START..END (YYYYMMDDHHMMSSZ).
certify() {
  openssl ca -batch -config "$ca/openssl.cnf" -preserveDN -notext -cert "$ks/public/identity_ca.cert.pem" \
    -keyfile "$ks/private/identity_ca.key.pem" -startdate "$2" -enddate "$3" -in "$ca/operator.csr" \
    -out "$out/$1.cert.pem" 2>"$ca/ca.log" || { cat "$ca/ca.log" >&2; exit 1; }
}
certify expired 20200101000000Z 20200103000000Z
certify future 20900101000000Z 20900103000000Z
rm -rf "$out/revoked"
cp -r "$out/keystore" "$out/revoked"
"$(dirname "$make_keystore")/revoke.sh" "$out/revoked" operator
echo "make_test_keystores: $out/{keystore,keystore-sign,foreign,expired.cert.pem,future.cert.pem,revoked}"
