#!/usr/bin/env bash
# tests/apps/install_deps_check.sh: scripts/install-deps.sh installs only what is missing and upgrades an installed
# package only where a missing one's dependencies ask for it, naming it (LE_NO_UPGRADES=1 refuses). dpkg-query, apt-get, id and sudo are fakes on PATH that log every call, so each case runs
# without root or network; the fake apt-get's simulation prints what Debian 12's apt printed on this machine for
# `apt-get -s install --no-upgrade libcurl4-openssl-dev` (four installed packages upgraded, one new).
# Usage: install_deps_check.sh SOURCE_DIR SCRATCH   (prints "install-deps: ok" when every case holds)
set -euo pipefail
source_dir=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch/bin"
log=$scratch/calls.log
fail() { echo "install-deps check FAILED: $*"; echo "--- calls:"; cat "$log" 2>/dev/null || true; exit 1; }

# dpkg-query: every package installed except those named in $FAKE_MISSING.
cat >"$scratch/bin/dpkg-query" <<'EOF'
#!/usr/bin/env bash
echo "dpkg-query $*" >>"$FAKE_LOG"
name=${!#}
case " ${FAKE_MISSING:-} " in *" $name "*) exit 1 ;; esac
printf 'install ok installed'
EOF
# apt-get: -s prints $FAKE_PLAN (failing while $FAKE_NO_LISTS names a file that exists, until `update` removes it).
cat >"$scratch/bin/apt-get" <<'EOF'
#!/usr/bin/env bash
echo "apt-get $*" >>"$FAKE_LOG"
if [ "$1" = update ]; then rm -f "${FAKE_NO_LISTS:-/nonexistent}"; exit 0; fi
if [ "$1" = -s ]; then
  if [ -e "${FAKE_NO_LISTS:-/nonexistent}" ]; then echo "E: Unable to locate package $3"; exit 100; fi
  printf '%s\n' "$FAKE_PLAN"
fi
exit 0
EOF
printf '#!/bin/sh\necho 1000\n' >"$scratch/bin/id"
printf '#!/usr/bin/env bash\necho "sudo $*" >>"$FAKE_LOG"\nexec "$@"\n' >"$scratch/bin/sudo"
chmod +x "$scratch/bin/"*

upgrade_plan='Inst curl [7.88.1-10+deb12u14] (7.88.1-10+deb12u15 Debian:12.15/oldstable [amd64]) []
Inst libcurl4 [7.88.1-10+deb12u14] (7.88.1-10+deb12u15 Debian:12.15/oldstable [amd64])
Inst libcurl4-openssl-dev (7.88.1-10+deb12u15 Debian:12.15/oldstable [amd64])
Conf libcurl4-openssl-dev (7.88.1-10+deb12u15 Debian:12.15/oldstable [amd64])'
new_only_plan='Inst clang-format (1:14.0-55.7~deb12u1 Debian:12.15/oldstable [amd64])
Conf clang-format (1:14.0-55.7~deb12u1 Debian:12.15/oldstable [amd64])'

# run NAME EXPECTED_STATUS [VAR=VALUE...]: the script with the fakes first on PATH; its output in $out.
run() {
  local name=$1 expected=$2
  shift 2
  : >"$log"
  set +e
  out=$(env PATH="$scratch/bin:$PATH" FAKE_LOG="$log" "$@" bash "$source_dir/scripts/install-deps.sh" ${ARGS:-} 2>&1)
  local status=$?
  set -e
  [ "$status" -eq "$expected" ] || fail "$name: exit status $status, expected $expected; output: $out"
}
installs() { grep -E '^apt-get install' "$log" || true; }
# Never `apt-get upgrade`, `dist-upgrade` or `full-upgrade`, whatever the case.
no_upgrade_command() { ! grep -Eq '^apt-get (-[^ ]+ )*(upgrade|dist-upgrade|full-upgrade)' "$log" || fail "$1: ran an apt-get upgrade"; }

# 1. Everything present: apt-get is never run.
run all-present 0 FAKE_MISSING=
grep -q "all .* packages present" <<<"$out" || fail "all-present: output $out"
! grep -q '^apt-get' "$log" || fail "all-present: apt-get was run"
grep -q 'dpkg-query .* clang-format$' "$log" || fail "clang-format is not in the package list"

# 2. A missing package whose install would upgrade installed ones, with LE_NO_UPGRADES=1: refused, each named,
#    nothing installed.
run upgrade-refused 1 FAKE_MISSING="libcairo2-dev" FAKE_PLAN="$upgrade_plan" LE_NO_UPGRADES=1
grep -q "curl 7.88.1-10+deb12u14 -> 7.88.1-10+deb12u15" <<<"$out" || fail "upgrade-refused: curl not named: $out"
grep -q "libcurl4 7.88.1-10+deb12u14 -> 7.88.1-10+deb12u15" <<<"$out" || fail "upgrade-refused: libcurl4 not named: $out"
! grep -q "libcurl4-openssl-dev .*->" <<<"$out" || fail "upgrade-refused: a new package counted as an upgrade: $out"
[ -z "$(installs)" ] || fail "upgrade-refused: installed anyway"
grep -q '^apt-get -s install --no-install-recommends --no-upgrade libcairo2-dev$' "$log" || fail "upgrade-refused: no simulation"
no_upgrade_command upgrade-refused

# 3. Only new packages: exactly the missing ones installed, with --no-upgrade, through sudo (not root), and the
#    cached lists used as they are (no update).
run new-only 0 FAKE_MISSING="clang-format gnuplot-nox" FAKE_PLAN="$new_only_plan"
[ "$(installs)" = "apt-get install -y -qq --no-install-recommends --no-upgrade gnuplot-nox clang-format" ] ||
  fail "new-only: installed: $(installs)"
grep -q '^sudo apt-get install' "$log" || fail "new-only: not through sudo"
! grep -q '^apt-get update' "$log" || fail "new-only: fetched the lists although the cached ones served"
no_upgrade_command new-only

# 4. No package lists yet (a fresh machine): fetched once, then the same checks.
touch "$scratch/no-lists"
run fresh-machine 0 FAKE_MISSING="clang-format" FAKE_PLAN="$new_only_plan" FAKE_NO_LISTS="$scratch/no-lists"
[ "$(grep -c '^apt-get update' "$log")" -eq 1 ] || fail "fresh-machine: apt-get update not run exactly once"
[ "$(installs)" = "apt-get install -y -qq --no-install-recommends --no-upgrade clang-format" ] || fail "fresh-machine: $(installs)"
no_upgrade_command fresh-machine

# 5. By default (a fresh machine whose image is older than the archive): the upgrades the dependencies ask for are
#    named and go through; still only the missing packages named, still --no-upgrade.
run upgrades-named 0 FAKE_MISSING="libcairo2-dev" FAKE_PLAN="$upgrade_plan"
[ "$(installs)" = "apt-get install -y -qq --no-install-recommends --no-upgrade libcairo2-dev" ] || fail "upgrades-named: $(installs)"
grep -q "libcurl4 7.88.1-10+deb12u14 -> 7.88.1-10+deb12u15" <<<"$out" || fail "upgrades-named: libcurl4 not named: $out"
no_upgrade_command upgrades-named

# 6. --check changes nothing: it says what would be installed and upgraded.
ARGS=--check run check-only 0 FAKE_MISSING="libcairo2-dev" FAKE_PLAN="$upgrade_plan"
grep -q "would install libcairo2-dev" <<<"$out" || fail "check-only: $out"
grep -q "curl 7.88.1-10+deb12u14 -> 7.88.1-10+deb12u15" <<<"$out" || fail "check-only: upgrade not shown: $out"
[ -z "$(installs)" ] || fail "check-only: installed"

# 7. Idempotent: run twice after an install, the second finds everything present.
run again 0 FAKE_MISSING=
grep -q "all .* packages present" <<<"$out" || fail "again: $out"

echo "install-deps: ok"
