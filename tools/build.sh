#!/usr/bin/env bash
# Configures (first time) or reconfigures the meson build in ./build and compiles it.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -f build/build.ninja ]; then meson setup --reconfigure build >/dev/null; else meson setup build; fi
meson compile -C build
