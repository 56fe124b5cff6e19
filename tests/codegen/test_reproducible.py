#!/usr/bin/env python3
"""Generated text is the same on every run: the build-time kernel generator, `derive` and
`export` (GiNaC's term order follows hashes seeded with addresses, so these programs rerun
themselves without address randomisation: src/codegen/stable_term_order.cpp).
Run by meson: test_reproducible.py GENERATOR PUNCHLINE_EXE SOURCE_DIR. Prints 'N passed, N failed'.
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

generator, exe, src = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])


def same_on_every_run(what, command, out):
    texts = []
    for run in range(3):
        p = subprocess.run(command, capture_output=True, text=True, timeout=600)
        check(f"{what}: run {run}", p.returncode == 0, p.stderr)
        if out:
            with open(out) as f:
                texts.append(f.read())
        else:
            texts.append(p.stdout)
    check(f"{what}: the same text on every run", texts[1:] == texts[:1] * 2 and texts[0])


# the largest kernels (a 'solve' profile, five parameters) and a mirrored symmetric one
for name in ("flat_rounded_asym.prof", "flat_rounded.prof"):
    prof = os.path.join(src, "profiles", name)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "kernels.cpp")
        same_on_every_run(f"{name}: built-in kernels", [generator, prof, out], out)
        for to, suffix in (("cpp", "hpp"), ("python", "py"), ("json", "json")):
            out = os.path.join(tmp, "exported." + suffix)
            same_on_every_run(f"{name}: export --to {to}", [exe, "export", prof, "--to", to, "-o", out], out)
        same_on_every_run(f"{name}: derive", [exe, "derive", prof], None)
report()
