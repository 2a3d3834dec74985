#!/usr/bin/env bash
# scripts/security on bad input: every refusal exits 2 and says what is wrong; nothing is
# overwritten. Run by ctest (SecurityInitTest).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expect RC PATTERN COMMAND...
  local rc="$1" pattern="$2"; shift 2
  local out got=0
  out="$("$@" 2>&1)" || got=$?
  if [[ $got -ne $rc ]] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> rc $got (want $rc), output: $out"; fail=1
  fi
}
expect 2 "must be open or secured" "$here/scripts/security" init --dir "$tmp/a" --public maybe
expect 2 "unknown command" "$here/scripts/security" frob
expect 0 "identities" "$here/scripts/security" init --dir "$tmp/a"
before="$(sha256sum "$tmp/a/ca.pem")"
expect 2 "already holds a CA" "$here/scripts/security" init --dir "$tmp/a"
[[ "$(sha256sum "$tmp/a/ca.pem")" == "$before" ]] || { echo "FAIL: the CA was overwritten"; fail=1; }
expect 0 "verifies" "$here/scripts/security" check --dir "$tmp/a"
# A document changed after signing, and a certificate of another CA, are named by file.
sed -i 's/ENCRYPT/NONE/' "$tmp/a/governance.p7s"
expect 1 "governance.p7s: its signature does not match" "$here/scripts/security" check --dir "$tmp/a"
expect 0 "identities" "$here/scripts/security" init --dir "$tmp/b" --ca-name other
cp "$tmp/b/tracker.pem" "$tmp/a/tracker.pem"
expect 1 "tracker.pem: not signed by" "$here/scripts/security" check --dir "$tmp/a"
expect 2 "ca.pem not found" "$here/scripts/security" check --dir "$tmp/none"
exit "$fail"
