#!/usr/bin/env bash
# revoke.sh: withdraws identities of a keystore made by make-keystore.sh before their end, with a
# certificate revocation list (CRL) of the identity CA, which Fast DDS 2.9.1's PKI-DH checks in
# every authentication handshake (docs/SECURITY.md, Revocation).
#
#   revoke.sh [--crl-days N] DIR [NAME...]
#
# Each NAME's certificate (DIR/enclaves/NAME/cert.pem) is added to the revoked list
# (DIR/private/revoked.index, openssl ca's index format), and DIR/public/identity_ca.crl.pem is
# (re)made from that list, signed by the identity CA. Without NAME only the CRL is renewed: it must
# be, before its next update (--crl-days, default: until the identity CA ends), or every
# authentication fails ("CRL has expired"). Copy public/identity_ca.crl.pem to every host and
# restart every process: the CRL is read when a participant is created, and a participant already
# authenticated stays so until one side restarts.
# Exit 0 done, 1 failed (the CRL left as it was), 2 bad arguments.
set -euo pipefail
prog=revoke

usage() { echo "usage: revoke.sh [--crl-days N] DIR [NAME...]"; }
die() {
  echo "$prog: $*" >&2
  exit 1
}
usage_error() {
  echo "$prog: $*" >&2
  usage >&2
  exit 2
}

crl_days=""
args=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --crl-days) [[ $# -ge 2 ]] || usage_error "--crl-days needs a value"; crl_days=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    -*) usage_error "unknown option '$1'" ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ ${#args[@]} -ge 1 ]] || usage_error "no keystore directory given"
dir=${args[0]}
names=("${args[@]:1}")
ca_cert=$dir/public/identity_ca.cert.pem
ca_key=$dir/private/identity_ca.key.pem
[[ -f $ca_cert ]] || usage_error "$dir: not a keystore (no public/identity_ca.cert.pem)"
[[ -f $ca_key ]] || usage_error "$dir: no private/identity_ca.key.pem: revoke where the CA keys are"
if [[ -z $crl_days ]]; then
  ca_end=$(date -u -d "$(openssl x509 -in "$ca_cert" -noout -enddate | sed 's/^notAfter=//')" +%s)
  crl_days=$(((ca_end - $(date -u +%s)) / 86400))
  ((crl_days >= 1)) || die "$ca_cert: the identity CA ends within a day: make a new keystore"
fi
[[ $crl_days =~ ^[1-9][0-9]{0,4}$ ]] || usage_error "--crl-days '$crl_days': a whole number of days from 1 to 99999"

work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_revoke_XXXXXX")
trap 'rm -rf "$work"' EXIT
index=$dir/private/revoked.index
cp "$index" "$work/index.txt" 2>/dev/null || : >"$work/index.txt"
now=$(date -u +%y%m%d%H%M%SZ)
for name in "${names[@]+"${names[@]}"}"; do
  [[ $name =~ ^[A-Za-z0-9_.-]+$ ]] || usage_error "'$name': not an enclave name"
  cert=$dir/enclaves/$name/cert.pem
  [[ -f $cert ]] || usage_error "$cert: no such identity in the keystore"
  openssl verify -CAfile "$ca_cert" "$cert" >/dev/null 2>&1 || die "$cert: not certified by $ca_cert"
  serial=$(openssl x509 -in "$cert" -noout -serial | sed 's/^serial=//')
  subject=$(openssl x509 -in "$cert" -noout -subject -nameopt compat | sed 's/^subject=//')
  end=$(date -u -d "$(openssl x509 -in "$cert" -noout -enddate | sed 's/^notAfter=//')" +%y%m%d%H%M%SZ)
  if grep -q "	$serial	" "$work/index.txt"; then
    echo "$prog: $name ($serial) was already revoked"
    continue
  fi
  printf 'R\t%s\t%s\t%s\tunknown\t%s\n' "$end" "$now" "$serial" "$subject" >>"$work/index.txt"
  echo "$prog: revoking $name (serial $serial)"
done
cat >"$work/ca.cnf" <<EOF
[ca]
default_ca = fcs
[fcs]
database = $work/index.txt
crlnumber = $work/crlnumber
default_md = sha256
crl_extensions = crl_ext
[crl_ext]
authorityKeyIdentifier = keyid:always
EOF
# The CRL number only grows: one more than the last CRL's.
last=$(openssl crl -in "$dir/public/identity_ca.crl.pem" -noout -crlnumber 2>/dev/null | sed 's/^crlNumber=0x//') || last=""
printf '%02X\n' $((16#${last:-0} + 1)) >"$work/crlnumber"
out=$(openssl ca -batch -config "$work/ca.cnf" -gencrl -crldays "$crl_days" -keyfile "$ca_key" -cert "$ca_cert" \
  -out "$work/crl.pem" 2>&1) || die "openssl ca -gencrl failed: $out"
openssl crl -in "$work/crl.pem" -CAfile "$ca_cert" -noout 2>/dev/null || die "the new CRL does not verify against $ca_cert"
install -m 600 "$work/index.txt" "$index"
install -m 644 "$work/crl.pem" "$dir/public/identity_ca.crl.pem"
echo "$prog: $dir/public/identity_ca.crl.pem: $(grep -c '^R' "$index") revoked, next update in $crl_days days;" \
  "copy it to every host and restart every process"
