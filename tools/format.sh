#!/usr/bin/env bash
# Formats every C++ file git tracks or would track (new files too) with the project's .clang-format
# (Debian 12's clang-format 14).
# The test `style` (tests/docs/check_style.py) fails when a file is not formatted this way.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' | xargs clang-format -i --style=file
