#!/usr/bin/env bash
# rameno's one list of system dependencies (Debian package names).
#   scripts/bootstrap.sh demo   what `make demo` needs: the compiler, the libraries, Node.js for the viewer
#   scripts/bootstrap.sh        all of it: the above, then the test and benchmark tools (`make test`, `make bench`)
#   scripts/bootstrap.sh compare  what `make demo` needs and Simbody, for `make bench-compare` only
# Installs what is missing when run as root; otherwise prints the exact apt-get line and stops.
# Idempotent: a second run with everything present installs nothing and prints one line.
set -euo pipefail

DEMO_PACKAGES=(
  build-essential   # g++ (C++20), make
  cmake             # build system, CTest
  ninja-build       # fast generator (optional, falls back to make)
  pkg-config
  libeigen3-dev     # linear algebra, rotations (Eigen 3.4)
  libcli11-dev      # command-line parsing
  libfmt-dev        # formatting
  libpugixml-dev    # X3D / XML
  nlohmann-json3-dev # JSON reports
  libtbb-dev        # oneTBB: frames solved in parallel
  nodejs            # the web viewer: npm ci + esbuild at build time
)
TEST_PACKAGES=(
  libgtest-dev      # GoogleTest
  libgmock-dev      # GoogleMock matchers
  libbenchmark-dev  # Google Benchmark (make bench)
  chromium          # headless browser for the viewer and X3D (X_ITE) tests; tests skip without it
  python3-dev       # the Python module (docs/PYTHON.md): Python's headers,
  python3-pybind11  #   its bindings (pybind11),
  python3-numpy     #   arrays,
  python3-pytest    #   its tests,
  python3-matplotlib #  the worked example's plots,
  python3-distributed # and Dask's distributed scheduler (the cluster example and its test)
  clang             # make fuzz: clang++ 14 with -fsanitize=fuzzer (tests/fuzz)
  libclang-rt-14-dev # libFuzzer and the sanitizer runtimes for clang 14
  llvm              # llvm-profdata and llvm-cov: the fuzz corpora's coverage (docs/RELIABILITY.md)
)
# `make bench-compare` only (rameno against Simbody's Assembler); neither demo nor test needs it.
COMPARE_PACKAGES=(
  libsimbody-dev    # Simbody 3.7: the Assembler OpenSim's inverse kinematics runs on
)

# Debian's nodejs comes without npm (its own package); NodeSource's nodejs carries npm and conflicts
# with Debian's, so npm is asked for only when no npm command is there.
command -v npm >/dev/null 2>&1 || DEMO_PACKAGES+=(npm)

case "${1:-all}" in
  demo) PACKAGES=("${DEMO_PACKAGES[@]}") ;;
  all)  PACKAGES=("${DEMO_PACKAGES[@]}" "${TEST_PACKAGES[@]}") ;;
  compare) PACKAGES=("${DEMO_PACKAGES[@]}" "${COMPARE_PACKAGES[@]}") ;;
  *)    echo "usage: scripts/bootstrap.sh [demo|all|compare]" >&2; exit 2 ;;
esac

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "bootstrap: missing Debian packages. Install them with:" >&2
  echo "  sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi

echo "bootstrap: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq || true
apt-get install -y -qq --no-install-recommends "${missing[@]}"
