#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent: installs only what is missing and
# upgrades nothing it need not: no `apt-get upgrade`, `--no-upgrade`, and only the missing packages named. An
# installed package is upgraded only where a missing one's Debian dependencies ask for its newer version (a -dev
# package wants exactly its library's version: on a fresh Debian 12 image libgif-dev upgrades libgif7); each such
# upgrade is named first, and LE_NO_UPGRADES=1 refuses them instead. Nothing is pinned beyond Debian's dependencies.
# Usage: scripts/install-deps.sh [--check]   (--check: say what would be installed or upgraded, change nothing)
set -euo pipefail
packages=(
  g++ cmake make pkg-config
  libbox2d-dev            # the physics world (Box2D 2.4.1)
  libeigen3-dev           # network linear algebra
  libboost-program-options-dev  # command-line flags
  nlohmann-json3-dev      # config, genome and checkpoint files
  libgtest-dev            # the test suite
  libbenchmark-dev        # apps/bench
  libcairo2-dev           # replay --render (PNG, SVG)
  libgif-dev              # replay --render (animated GIF)
  gnuplot-nox             # fitness figures
  clang                   # scripts/fuzz.sh: the libFuzzer targets (the `fuzz` preset)
  libclang-rt-14-dev      # scripts/fuzz.sh: libclang_rt.fuzzer and the sanitizer runtimes for clang 14
  clang-format            # CI's formatting check (.clang-format)
  libopenmpi-dev openmpi-bin  # mpirun evolve (cluster/, CMake option LE_WITH_MPI)
  slurm-wlm munge         # the Slurm test (ctest -L slurm): slurmctld, slurmd, sbatch/srun, the PMIx plugin; munged
  chromium                # the report page's browser test (headless, from file://; tests/report)
)
check=0
case "${1:-}" in
  --check) check=1 ;;
  "") ;;
  *) echo "install-deps: unknown argument $1 (expected --check or nothing)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
# --no-upgrade: a named package already installed stays as it is (none is named: only missing ones are).
install=(apt-get install -y -qq --no-install-recommends --no-upgrade)

# What apt would do, simulated (no root needed): "Inst NAME [OLD] (NEW ...)" upgrades an installed package,
# "Inst NAME (NEW ...)" installs a new one. Fails when the package lists lack a package (none fetched yet).
simulate() { apt-get -s install --no-install-recommends --no-upgrade "${missing[@]}" 2>&1; }
if ! plan=$(simulate); then
  # The lists are fetched only when the cached ones cannot serve the install: a fresh machine has none.
  if [ "$check" -eq 1 ]; then
    echo "install-deps: would fetch the package lists (apt-get update) and install ${missing[*]}"
    exit 0
  fi
  $sudo apt-get update -qq
  plan=$(simulate) || { echo "$plan" >&2; echo "install-deps: apt cannot install ${missing[*]}" >&2; exit 1; }
fi
upgrades=$(sed -n 's/^Inst \([^ ]*\) \[\([^]]*\)\] (\([^ ]*\).*/\1 \2 -> \3/p' <<<"$plan")
if [ "$check" -eq 1 ]; then
  echo "install-deps: would install ${missing[*]}"
  [ -z "$upgrades" ] || printf 'install-deps: and would upgrade, as their dependencies ask (refused with LE_NO_UPGRADES=1):\n%s\n' "$upgrades"
  exit 0
fi
if [ -n "$upgrades" ]; then
  if [ "${LE_NO_UPGRADES:-0}" = 1 ]; then
    {
      echo "install-deps: installing ${missing[*]} would upgrade these installed packages (their newer versions are what"
      echo "Debian's dependencies of the missing ones ask for):"
      sed 's/^/  /' <<<"$upgrades"
      echo "install-deps: nothing was installed (LE_NO_UPGRADES=1); upgrade them yourself, or run again without it"
    } >&2
    exit 1
  fi
  {
    echo "install-deps: Debian's dependencies of the missing packages upgrade these installed ones (LE_NO_UPGRADES=1 refuses):"
    sed 's/^/  /' <<<"$upgrades"
  } >&2
fi
echo "install-deps: installing ${missing[*]}"
$sudo "${install[@]}" "${missing[@]}"
