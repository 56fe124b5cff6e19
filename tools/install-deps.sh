#!/usr/bin/env bash
# Installs everything punchline needs to build and test, from Debian packages only.
# Idempotent: apt-get skips what is already installed.
set -euo pipefail

packages=(
  g++ meson ninja-build pkg-config       # toolchain and build system
  libginac-dev libcln-dev                # symbolic derivation, arbitrary precision
  libflint-dev libflint-arb-dev          # Arb: complex 2F1 at any precision
  libgsl-dev                             # quadrature and root finding (tests, numeric checks)
  libeigen3-dev                          # arrays for grid evaluation
  libxsimd-dev                           # SIMD lanes of the block kernels (header-only)
  doctest-dev                            # unit tests
  libcli11-dev                           # command-line parsing
  libtomlplusplus-dev                    # scene files (TOML)
  nlohmann-json3-dev                     # manifests (JSON)
  python3                                # meson itself, CLI tests
  python3-numpy python3-scipy python3-mpmath  # exported Python modules (and their test)
  pybind11-dev python3-dev               # the Python module (python/, `import punchline`)
  texlive-latex-base                     # pdflatex: the exported LaTeX is compiled in the tests
  clang libclang-rt-14-dev               # libFuzzer and clang's sanitizer runtimes (tools/fuzz.sh)
  clang-format                           # the C++ layout (.clang-format, tools/format.sh, the test `style`)
  gnuplot-nox python3-pil                # figures (scenes' [[plot]], docs/examples/), their pixels in tests
  python3-vtk9                           # the tests read the VTK outputs back with VTK's own reader
  libopenmpi-dev openmpi-bin             # `mpirun punchline sweep`: parameter studies over MPI ranks
)

if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
