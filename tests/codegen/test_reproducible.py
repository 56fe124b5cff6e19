#!/usr/bin/env python3
"""The build-time kernel generator gives the same text on every run (tools/generate_kernels.cpp:
GiNaC's term order follows hashes seeded with addresses, so the generator runs without address
randomisation). Run by meson: test_reproducible.py GENERATOR SOURCE_DIR. Prints 'N passed, N failed'.
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

generator, src = sys.argv[1], os.path.abspath(sys.argv[2])
# the largest kernels (a 'solve' profile, five parameters) and a mirrored symmetric one
for name in ("flat_rounded_asym.prof", "flat_rounded.prof"):
    with tempfile.TemporaryDirectory() as tmp:
        texts = []
        for run in range(3):
            out = os.path.join(tmp, f"kernels{run}.cpp")
            p = subprocess.run([generator, os.path.join(src, "profiles", name), out], capture_output=True, text=True,
                               timeout=600)
            check(f"{name}: generator run {run}", p.returncode == 0, p.stderr)
            with open(out) as f:
                texts.append(f.read())
        check(f"{name}: the same kernels on every run", texts[1:] == texts[:1] * 2)
report()
