#!/usr/bin/env bash
# Installs every Debian package stirdem needs to build, test and benchmark.
# Does nothing when they are all present.
set -euo pipefail

packages=(
  cmake g++ make                 # toolchain
  libtomlplusplus-dev            # case files (TOML)
  libcli11-dev                   # command line
  nlohmann-json3-dev             # JSON summaries
  libfmt-dev                     # text formatting
  libcsv-dev                     # lab tables (CSV/TSV tokenising)
  zlib1g-dev                     # checkpoints (CRC-32)
  libeigen3-dev                  # the fluid solver's pressure equation (sparse Cholesky)
  libassimp-dev                  # triangle meshes (STL and the other formats Assimp reads)
  libopenmpi-dev openmpi-bin     # sweeps over MPI ranks (optional at build time)
  liggghts                       # cross-validation: the exported decks run (tests/cli/export_cli_test, validation/)
  python3                        # the layer check (scripts/check_layers.py), scripts/*.py
  python3-matplotlib             # figures (python/stirdem_figures.py)
  python3-pandas python3-pytest  # the Python reader (python/stirdem) and its tests
  python3-vtk9                   # the frames read back by VTK's own readers (python/tests)
  chromium                       # the HTML report as a browser shows it (tests/cli/report_test)
  libgtest-dev libgmock-dev      # tests
  libbenchmark-dev               # benchmarks
  clang-format                   # code formatting
  clang libomp-dev               # the sanitizer and fuzz build (scripts/sanitize.sh): libFuzzer, OpenMP
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
