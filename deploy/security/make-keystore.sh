#!/usr/bin/env bash
# make-keystore.sh: a DDS-Security keystore for the FCS bus (Fast DDS builtin PKI-DH,
# Access-Permissions, AES-GCM-GMAC), with openssl only. The layout (docs/SECURITY.md):
#
#   DIR/public/identity_ca.cert.pem      the CA that signs the identities (one per enclave)
#   DIR/public/permissions_ca.cert.pem   the CA that signs governance and permissions
#   DIR/private/{identity,permissions}_ca.key.pem    the CA keys (0600); keep them off the targets
#   DIR/enclaves/governance.{xml,p7s}    the one governance document, copied into each enclave
#   DIR/enclaves/NAME/cert.pem key.pem governance.xml governance.p7s permissions.xml permissions.p7s
#
# NAME and each identity's topics come from the bus table through our own build's
# `fcs-config bus --format grants` (nothing here restates the bus).
#
# Usage: make-keystore.sh [--days N] [--protection ENCRYPT|SIGN] [--domains MIN-MAX]
#                         [--fcs-config PATH] [--force] DIR
# Exit 0 done, 1 failed (nothing left half-written at DIR), 2 bad arguments.
set -euo pipefail

prog=make-keystore
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

usage() {
  cat <<EOF
usage: make-keystore.sh [options] DIR
  --days N              validity of the identity certificates and permission grants, in days
                        (default 365; the CAs get one day more, so that they outlive what they sign)
  --protection KIND     ENCRYPT (default) or SIGN: the protection of discovery, liveliness and every
                        fcs topic's submessages and payloads (the governance document)
  --domains MIN-MAX     the DDS domain ids the governance and permissions cover (default 0-232)
  --fcs-config PATH     our build's fcs-config (default: $repo/build/bin/fcs-config)
  --force               replace an existing keystore at DIR
EOF
}

die() {
  echo "$prog: $*" >&2
  exit 1
}
usage_error() {
  echo "$prog: $*" >&2
  usage >&2
  exit 2
}

days=365
protection=ENCRYPT
domains=0-232
fcs_config="$repo/build/bin/fcs-config"
force=0
dir=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --days) [[ $# -ge 2 ]] || usage_error "--days needs a value"; days=$2; shift 2 ;;
    --protection) [[ $# -ge 2 ]] || usage_error "--protection needs a value"; protection=$2; shift 2 ;;
    --domains) [[ $# -ge 2 ]] || usage_error "--domains needs a value"; domains=$2; shift 2 ;;
    --fcs-config) [[ $# -ge 2 ]] || usage_error "--fcs-config needs a value"; fcs_config=$2; shift 2 ;;
    --force) force=1; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) usage_error "unknown option '$1'" ;;
    *) [[ -z $dir ]] || usage_error "one DIR only ('$dir', then '$1')"; dir=$1; shift ;;
  esac
done
[[ -n $dir ]] || usage_error "no keystore directory given"
[[ $days =~ ^[1-9][0-9]{0,4}$ ]] || usage_error "--days '$days': a whole number of days from 1 to 99999"
[[ $protection == ENCRYPT || $protection == SIGN ]] || usage_error "--protection '$protection': ENCRYPT or SIGN"
[[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] || usage_error "--domains '$domains': MIN-MAX, e.g. 0-232"
domain_min=$((10#${BASH_REMATCH[1]}))
domain_max=$((10#${BASH_REMATCH[2]}))
((domain_min <= domain_max && domain_max <= 232)) || usage_error "--domains '$domains': 0 <= MIN <= MAX <= 232"
command -v openssl >/dev/null || die "openssl not found (deploy/install-deps.sh installs it)"
[[ -x $fcs_config ]] || die "$fcs_config: no fcs-config there (build it, or give --fcs-config PATH)"

# DIR: absent, an empty directory, or (with --force) a keystore this script made; never anything else.
is_keystore() { [[ -f $1/public/identity_ca.cert.pem || -d $1/enclaves || -d $1/private ]]; }
if [[ -e $dir || -L $dir ]]; then
  if [[ -d $dir && -z $(ls -A "$dir") ]]; then
    :
  elif [[ -d $dir ]] && is_keystore "$dir"; then
    ((force)) || die "$dir: a keystore is already there (--force replaces it)"
  else
    die "$dir: exists and is not a keystore; not touching it"
  fi
fi

grants=$("$fcs_config" bus --format grants) || die "$fcs_config bus --format grants failed"
topics=$("$fcs_config" bus --format topics) || die "$fcs_config bus --format topics failed"
[[ -n $grants && -n $topics ]] || die "$fcs_config printed no grants or no topics"

# Everything is made in a sibling directory and moved to DIR at the end.
parent=$(dirname "$dir")
mkdir -p "$parent" || die "$parent: cannot create it"
work=$(mktemp -d "$parent/.$(basename "$dir").new.XXXXXX") || die "$parent: cannot create a directory there"
trap 'rm -rf "$work"' EXIT
umask 077
mkdir -p "$work/public" "$work/private" "$work/enclaves"

# run CMD...: runs an openssl step, its messages shown only when it fails.
run() {
  local out
  if ! out=$("$@" 2>&1); then
    die "$* failed: $out"
  fi
}

# X.509 extensions. PKI-DH verifies the chain only (no purpose), but OpenSSL needs CA:TRUE on the
# trust anchors, and the permissions CA signs the S/MIME documents itself, which OpenSSL's smime
# purpose check accepts only with digitalSignature (or nonRepudiation) in its key usage.
cat >"$work/openssl.cnf" <<'EOF'
[req]
distinguished_name = req_dn
[req_dn]
[ca_ext]
basicConstraints = critical, CA:TRUE, pathlen:0
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid:always
[identity_ext]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid:always
EOF
cnf=$work/openssl.cnf

new_key() { run openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -pkeyopt ec_param_enc:named_curve -out "$1"; }
serial() { echo "0x$(openssl rand -hex 16)"; }

# make_ca NAME SUBJECT: a self-signed ECDSA P-256 CA.
make_ca() {
  new_key "$work/private/$1.key.pem"
  run openssl req -new -x509 -config "$cnf" -extensions ca_ext -key "$work/private/$1.key.pem" -sha256 \
    -days $((days + 1)) -set_serial "$(serial)" -subj "$2" -out "$work/public/$1.cert.pem"
}
# Two CAs, never one: Fast DDS 2.9.1 accepts a permissions document signed by any certificate that
# chains to the permissions CA, so with a shared CA every identity could sign its own permissions.
make_ca identity_ca "/O=FCS/CN=FCS Identity CA"
make_ca permissions_ca "/O=FCS/CN=FCS Permissions CA"

# sign IN OUT: the S/MIME (text/plain, detached) signature of IN by the permissions CA.
sign() {
  run openssl smime -sign -text -md sha256 -in "$1" -out "$2" \
    -signer "$work/public/permissions_ca.cert.pem" -inkey "$work/private/permissions_ca.key.pem"
}

# Governance. Origin authentication on submessages: every reader of a topic holds its writers' key
# material, so without receiver-specific MACs a reader (monitor, recorder) could forge a writer's
# fault commands to the actuator bank. RTPS messages are signed in both variants (rejected before
# any submessage is parsed when not from an authenticated peer) but not encrypted again: their
# submessages and payloads already are under ENCRYPT. SIGN leaves the bus readable, for comparing
# the cost of encryption: the signed submessage covers the payload, so the payload itself is not
# signed again (data_protection_kind NONE). Fast DDS 2.9.1 cannot do data_protection_kind SIGN in a
# full loop: its crypto plugin then loses the writers ("Cannot find local writer" in
# encode_writer_submessage) and no status sample ever arrives.
metadata_kind=${protection}_WITH_ORIGIN_AUTHENTICATION
data_kind=$protection
[[ $protection == SIGN ]] && data_kind=NONE
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- FCS governance, made by deploy/security/make-keystore.sh (protection $protection). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$protection</discovery_protection_kind>
      <liveliness_protection_kind>$protection</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
EOF
  while read -r topic; do
    [[ $topic =~ ^[a-z0-9_/]+$ ]] || die "fcs-config printed a topic name this script does not expect: '$topic'"
    cat <<EOF
        <topic_rule>
          <topic_expression>$topic</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$metadata_kind</metadata_protection_kind>
          <data_protection_kind>$data_kind</data_protection_kind>
        </topic_rule>
EOF
  done <<<"$topics"
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$work/enclaves/governance.xml"
sign "$work/enclaves/governance.xml" "$work/enclaves/governance.p7s"

# criteria ELEMENT TOPICS: a <publish> or <subscribe> of the comma-separated TOPICS on the run
# partitions fcs.run.<ID> (endpoints on the default partition are refused).
criteria() {
  [[ $2 != - ]] || return 0
  echo "        <$1>"
  echo "          <topics>"
  local t
  for t in ${2//,/ }; do
    [[ $t =~ ^[a-z0-9_/]+$ ]] || die "fcs-config printed a topic name this script does not expect: '$t'"
    echo "            <topic>$t</topic>"
  done
  echo "          </topics>"
  echo "          <partitions><partition>fcs.run.*</partition></partitions>"
  echo "        </$1>"
}

# The permissions' validity is read by Fast DDS with mktime, i.e. in the process's local time zone:
# not_before is set a day early so that no time zone sees a fresh grant as not yet valid.
not_before=$(date -u -d '1 day ago' +%Y-%m-%dT%H:%M:%S)
while read -r name publishes subscribes; do
  [[ $name =~ ^[a-z][a-z0-9_]*$ && -n $subscribes ]] || die "fcs-config printed a grant line this script does not expect: '$name $publishes $subscribes'"
  enclave=$work/enclaves/$name
  mkdir "$enclave"
  new_key "$enclave/key.pem"
  run openssl req -new -config "$cnf" -key "$enclave/key.pem" -subj "/O=FCS/CN=$name" -out "$work/$name.csr"
  run openssl x509 -req -in "$work/$name.csr" -CA "$work/public/identity_ca.cert.pem" \
    -CAkey "$work/private/identity_ca.key.pem" -set_serial "$(serial)" -days "$days" -sha256 \
    -extfile "$cnf" -extensions identity_ext -out "$enclave/cert.pem"
  # Fast DDS compares <subject_name> with the certificate's subject printed in RFC 2253 order
  # (last RDN first: CN=...,O=FCS), so it is read back from the certificate rather than written.
  fields=$(openssl x509 -in "$enclave/cert.pem" -noout -nameopt RFC2253,-esc_msb -subject -enddate)
  subject=$(sed -n 's/^subject=//p' <<<"$fields")
  not_after=$(date -u -d "$(sed -n 's/^notAfter=//p' <<<"$fields")" +%Y-%m-%dT%H:%M:%S)
  [[ -n $subject && -n $not_after ]] || die "$enclave/cert.pem: cannot read back its subject and end date"
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of '$name', made by deploy/security/make-keystore.sh from fcs-config bus --format grants. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
        </domains>
EOF
    criteria publish "$publishes"
    criteria subscribe "$subscribes"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$enclave/permissions.xml"
  sign "$enclave/permissions.xml" "$enclave/permissions.p7s"
  cp "$work/enclaves/governance.xml" "$work/enclaves/governance.p7s" "$enclave/"
  rm -f "$work/$name.csr"
done <<<"$grants"
rm -f "$cnf"

# Readable by all but the private keys (0600) and private/ (0700).
chmod 755 "$work" "$work/public" "$work/enclaves" "$work"/enclaves/*/
chmod 700 "$work/private"
find "$work" -type f ! -name '*key.pem' -exec chmod 644 {} +
if [[ -e $dir ]]; then
  rm -rf "$dir" || die "$dir: cannot remove the old keystore"
fi
mv "$work" "$dir" || die "$dir: cannot move the new keystore there"
trap - EXIT
echo "$prog: $dir: $(wc -l <<<"$grants") enclaves ($(cut -d' ' -f1 <<<"$grants" | tr '\n' ' ' | sed 's/ $//'))," \
  "protection $protection, domains $domain_min-$domain_max, valid $days days"
