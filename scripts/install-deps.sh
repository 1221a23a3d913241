#!/usr/bin/env bash
# Installs exactly the Debian packages that calforge's build, tests and
# scripts need. Idempotent; prints nothing when everything is present.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake ninja-build g++ gcc clang pkg-config git
  # libraries (found by CMake with find_package / pkg-config)
  libeigen3-dev          # Eigen
  libnlopt-dev libnlopt-cxx-dev   # NLopt
  coinor-libipopt-dev    # Ipopt
  libhdf5-dev            # HDF5 C library + high-level (dimension scales)
  libtomlplusplus-dev    # toml++: config files
  libcli11-dev           # CLI11: command line
  nlohmann-json3-dev     # JSON output
  libboost-math-dev      # Boost.Math: bracketed root finding
  libssl-dev             # OpenSSL libcrypto: SHA-256 provenance
  libxml2-dev            # libxml2: CDFX (ASAM CDF 2.0 XML) reader
  libelf-dev             # elfutils libelf: calforge a2l update reads the ECU image's symbols
  libopenmpi-dev openmpi-bin   # OpenMPI: calforge study under mpirun (CMake option CALFORGE_MPI)
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  libxml2-utils          # xmllint: the CDFX well-formedness test
  fuzzylite              # fuzzylite program: the FLL oracle test of the scooter fuzzy system (GPL-3, never linked)
  # figures and the HTML report (scripts/plots/, scripts/report.py)
  python3-matplotlib python3-h5py python3-numpy
  # the C99 runtime's checks (tests/runtime_checks): static analysis, ECU build
  cppcheck               # cppcheck over src/runtime/ and its MISRA C:2012 add-on
  gcc-arm-none-eabi libnewlib-arm-none-eabi   # Cortex-M4F build of the runtime
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
