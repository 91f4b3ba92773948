#!/usr/bin/env bash
# deploy/security/make-keystore.sh: the layout, two separate ECDSA P-256 CAs, every identity
# certificate verifying against the identity CA only, every signed document against the
# permissions CA only, the grants as fcs-config derives them from the bus table, the governance
# per --protection, and the refusals (existing keystore, a directory that is none, bad arguments).
# test_keystore.sh MAKE_KEYSTORE FCS_CONFIG
set -uo pipefail
make_keystore=$1 fcs_config=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_keystore_XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL (test_keystore): $*" >&2
  exit 1
}
ks=$work/ks
out=$("$make_keystore" --fcs-config "$fcs_config" --days 10 "$ks" 2>&1) || fail "make-keystore failed: $out"

# ------------------------------------------------------------------ layout
identities=(plant guidance controller controller_standby allocator actuator_bank fdir operator monitor recorder bridge)
for f in public/identity_ca.cert.pem public/permissions_ca.cert.pem private/identity_ca.key.pem \
  private/permissions_ca.key.pem enclaves/governance.xml enclaves/governance.p7s; do
  [[ -f $ks/$f ]] || fail "$f missing"
done
[[ $(stat -c %a "$ks/private") == 700 ]] || fail "private/ is $(stat -c %a "$ks/private"), not 700"
mapfile -t made < <(cd "$ks/enclaves" && find . -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort)
mapfile -t want < <(printf '%s\n' "${identities[@]}" | sort)
[[ ${made[*]} == "${want[*]}" ]] || fail "enclaves are '${made[*]}', expected '${want[*]}'"
for n in "${identities[@]}"; do
  for f in cert.pem key.pem governance.xml governance.p7s permissions.xml permissions.p7s; do
    [[ -f $ks/enclaves/$n/$f ]] || fail "enclaves/$n/$f missing"
  done
  [[ $(stat -c %a "$ks/enclaves/$n/key.pem") == 600 ]] || fail "enclaves/$n/key.pem is not 0600"
  cmp -s "$ks/enclaves/$n/governance.p7s" "$ks/enclaves/governance.p7s" || fail "enclaves/$n/governance.p7s is not the one governance"
done

# ------------------------------------------------------------------ the CAs and certificates
icap=$ks/public/identity_ca.cert.pem pcap=$ks/public/permissions_ca.cert.pem
fp() { openssl x509 -in "$1" -noout -fingerprint -sha256; }
pubkey() { openssl x509 -in "$1" -noout -pubkey; }
[[ $(fp "$icap") != "$(fp "$pcap")" ]] || fail "the identity and permissions CAs are one certificate"
[[ $(pubkey "$icap") != "$(pubkey "$pcap")" ]] || fail "the identity and permissions CAs share a key"
is_p256() {
  local text
  text=$(openssl x509 -in "$1" -noout -text)
  grep -q 'ASN1 OID: prime256v1' <<<"$text" && grep -q 'Signature Algorithm: ecdsa-with-SHA256' <<<"$text"
}
for c in "$icap" "$pcap"; do
  is_p256 "$c" || fail "$c is not an ECDSA P-256 / SHA-256 certificate"
  openssl x509 -in "$c" -noout -ext basicConstraints | grep -q 'CA:TRUE' || fail "$c is not a CA"
done
for n in "${identities[@]}"; do
  c=$ks/enclaves/$n/cert.pem
  is_p256 "$c" || fail "$c is not an ECDSA P-256 / SHA-256 certificate"
  openssl x509 -in "$c" -noout -ext basicConstraints | grep -q 'CA:FALSE' || fail "$c: no CA:FALSE"
  openssl verify -CAfile "$icap" "$c" >/dev/null 2>&1 || fail "$c does not verify against the identity CA"
  if openssl verify -CAfile "$pcap" "$c" >/dev/null 2>&1; then fail "$c verifies against the permissions CA"; fi
  [[ $(openssl pkey -in "$ks/enclaves/$n/key.pem" -pubout) == "$(pubkey "$c")" ]] || fail "enclaves/$n: key.pem is not cert.pem's key"
  subject=$(openssl x509 -in "$c" -noout -nameopt RFC2253 -subject)
  [[ $subject == "subject=CN=$n,O=FCS" ]] || fail "$c: subject '$subject'"
  grep -q "<subject_name>CN=$n,O=FCS</subject_name>" "$ks/enclaves/$n/permissions.xml" ||
    fail "enclaves/$n/permissions.xml: no <subject_name>CN=$n,O=FCS</subject_name> (the RFC 2253 order)"
done

# ------------------------------------------------------------------ the signed documents
while IFS= read -r p7s; do
  xml=${p7s%.p7s}.xml
  # S/MIME text mode signs the canonical form, CRLF line ends.
  content=$(openssl smime -verify -text -in "$p7s" -CAfile "$pcap" 2>/dev/null | tr -d '\r') ||
    fail "$p7s does not verify against the permissions CA"
  [[ $content == "$(cat "$xml")" ]] || fail "$p7s does not sign $xml"
  if openssl smime -verify -text -in "$p7s" -CAfile "$icap" >/dev/null 2>&1; then
    fail "$p7s verifies against the identity CA"
  fi
done < <(find "$ks/enclaves" -name '*.p7s')

# ------------------------------------------------------------------ the grants
# topics_of FILE ELEMENT: the topics of <ELEMENT> in a permissions document, comma-separated, or "-".
topics_of() {
  local t
  t=$(sed -n "/<$2>/,/<\/$2>/p" "$1" | sed -n 's:.*<topic>\(.*\)</topic>.*:\1:p' | paste -sd,)
  echo "${t:--}"
}
grants=$("$fcs_config" bus --format grants) || fail "fcs-config bus --format grants failed"
[[ $(wc -l <<<"$grants") -eq ${#identities[@]} ]] || fail "fcs-config printed $(wc -l <<<"$grants") grants"
while read -r n publishes subscribes; do
  perm=$ks/enclaves/$n/permissions.xml
  [[ $(topics_of "$perm" publish) == "$publishes" ]] || fail "$n publishes '$(topics_of "$perm" publish)', bus says '$publishes'"
  [[ $(topics_of "$perm" subscribe) == "$subscribes" ]] || fail "$n subscribes '$(topics_of "$perm" subscribe)', bus says '$subscribes'"
  grep -q '<default>DENY</default>' "$perm" || fail "$n: default is not DENY"
  [[ $(grep -c '<partition>fcs.run.\*</partition>' "$perm") -eq $(grep -c '<topics>' "$perm") ]] ||
    fail "$n: not every publish/subscribe is on partition fcs.run.*"
done <<<"$grants"
# The policy in the bus table's terms: who may write fault commands, who only listens.
writers=$(grep -l '<topic>fcs/fault_command</topic>' "$ks"/enclaves/*/permissions.xml | while read -r f; do
  [[ $(topics_of "$f" publish) == *fcs/fault_command* ]] && basename "$(dirname "$f")"
done | paste -sd' ')
[[ $writers == "bridge operator" ]] || fail "fcs/fault_command writers are '$writers', expected the bridge and operator"
for n in monitor recorder; do
  [[ $(topics_of "$ks/enclaves/$n/permissions.xml" publish) == - ]] || fail "$n may publish"
  [[ $(topics_of "$ks/enclaves/$n/permissions.xml" subscribe) == $("$fcs_config" bus --format topics | paste -sd,) ]] ||
    fail "$n does not subscribe every topic"
done
[[ $(grep '^controller ' <<<"$grants" | cut -d' ' -f2-) == $(grep '^controller_standby ' <<<"$grants" | cut -d' ' -f2-) ]] ||
  fail "controller_standby's grants are not the controller's"

# ------------------------------------------------------------------ the governance
gov=$ks/enclaves/governance.xml
for want in '<allow_unauthenticated_participants>false<' '<enable_join_access_control>true<' \
  '<discovery_protection_kind>ENCRYPT<' '<liveliness_protection_kind>ENCRYPT<' '<rtps_protection_kind>SIGN<'; do
  grep -q "$want" "$gov" || fail "governance: no $want"
done
while read -r t; do
  grep -q "<topic_expression>$t</topic_expression>" "$gov" || fail "governance: no topic rule for $t"
done < <("$fcs_config" bus --format topics)
n_topics=$("$fcs_config" bus --format topics | wc -l)
[[ $(grep -c '<data_protection_kind>ENCRYPT<' "$gov") -eq $n_topics ]] || fail "governance: not every topic's data ENCRYPTed"
[[ $(grep -c '<metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION<' "$gov") -eq $n_topics ]] ||
  fail "governance: not every topic's metadata ENCRYPT_WITH_ORIGIN_AUTHENTICATION"
[[ $(grep -c '<enable_write_access_control>true<' "$gov") -eq $n_topics ]] || fail "governance: write access control off somewhere"
[[ $(grep -c '<enable_read_access_control>true<' "$gov") -eq $n_topics ]] || fail "governance: read access control off somewhere"
sign=$work/sign
mkdir "$sign"  # an empty directory is no keystore yet: it is used
"$make_keystore" --fcs-config "$fcs_config" --protection SIGN "$sign" >/dev/null 2>&1 || fail "make-keystore --protection SIGN (into an empty directory) failed"
grep -q '<discovery_protection_kind>SIGN<' "$sign/enclaves/governance.xml" || fail "SIGN: discovery not SIGN"
[[ $(grep -c '<data_protection_kind>NONE<' "$sign/enclaves/governance.xml") -eq $n_topics ]] ||
  fail "SIGN: payloads not left to the signed submessage (data_protection_kind NONE)"
[[ $(grep -c '<metadata_protection_kind>SIGN_WITH_ORIGIN_AUTHENTICATION<' "$sign/enclaves/governance.xml") -eq $n_topics ]] ||
  fail "SIGN: submessages not signed with origin authentication"
if grep -q ENCRYPT "$sign/enclaves/governance.xml"; then fail "SIGN: the governance still encrypts something"; fi

# ------------------------------------------------------------------ refusals
before=$(fp "$icap")
out=$("$make_keystore" --fcs-config "$fcs_config" "$ks" 2>&1)
[[ $? -eq 1 && $out == *"already there"* ]] || fail "an existing keystore was not refused: $out"
[[ $(fp "$icap") == "$before" ]] || fail "the refused run changed the keystore"
"$make_keystore" --fcs-config "$fcs_config" --force "$ks" >/dev/null 2>&1 || fail "--force failed"
[[ $(fp "$ks/public/identity_ca.cert.pem") != "$before" ]] || fail "--force left the old identity CA"
[[ -z $(find "$work" -maxdepth 1 -name '.*.new.*') ]] || fail "a work directory was left behind"
mkdir "$work/other" && touch "$work/other/notes.txt"
out=$("$make_keystore" --fcs-config "$fcs_config" --force "$work/other" 2>&1)
[[ $? -eq 1 && $out == *"not a keystore"* && -f $work/other/notes.txt ]] || fail "--force on a non-keystore: $out"
expect_usage() {
  local out
  out=$("$make_keystore" --fcs-config "$fcs_config" "$@" 2>&1)
  [[ $? -eq 2 && $out == *"$1"* ]] || fail "make-keystore $*: not a usage error naming $1 ($out)"
}
expect_usage --protection NONE "$work/x"
expect_usage --days 0 "$work/x"
expect_usage --days ten "$work/x"
expect_usage --domains 5-300 "$work/x"
expect_usage --bogus "$work/x"
out=$("$make_keystore" --fcs-config "$work/no-such-fcs-config" "$work/x" 2>&1)
[[ $? -eq 1 && $out == *no-such-fcs-config* ]] || fail "a missing fcs-config: $out"
[[ ! -e $work/x ]] || fail "a refused run left $work/x"
echo "test_keystore: ok (${#identities[@]} enclaves)"
