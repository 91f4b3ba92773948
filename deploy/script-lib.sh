# shellcheck shell=bash
# Sourced by the deploy scripts: their messages and usage, one way.
#   say MESSAGE...        "NAME: MESSAGE" on stderr, NAME the running script's name without .sh
#   die CODE MESSAGE...   say, then exit CODE (1 a failure, 2 bad usage)
#   header_usage          the running script's header comment (after the #! line, up to the
#                         first line that is not a comment), for --help and usage errors
say() { echo "$(basename "$0" .sh): $*" >&2; }
die() {
  local code=$1
  shift
  say "$*"
  exit "$code"
}
header_usage() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
}
