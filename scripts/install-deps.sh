#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent: installs only what is missing.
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
  libopenmpi-dev openmpi-bin  # mpirun evolve (cluster/, CMake option LE_WITH_MPI)
  slurm-wlm munge         # the Slurm test (ctest -L slurm): slurmctld, slurmd, sbatch/srun, the PMIx plugin; munged
  chromium                # the report page's browser test (headless, from file://; tests/report)
)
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
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
