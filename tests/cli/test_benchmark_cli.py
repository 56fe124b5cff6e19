#!/usr/bin/env python3
"""`punchline-benchmark`'s errors (tools/benchmark.cpp): a PROFILES_DIR without the inputs a mode reads,
bad POINTS and unknown arguments give exit status 2 and one message naming the path or the
argument, before anything is measured, and `--trade DIR` then writes nothing.

Run by meson: test_benchmark_cli.py BENCHMARK_EXE SOURCE_DIR. Prints 'N passed, N failed'.
"""
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def refused(what, args, words):
    code, out, err = run(*args)
    lines = [line for line in err.splitlines() if line.startswith("punchline-benchmark:")]
    check(f"{what}: exit status 2", code == 2, f"{code}: {err}")
    check(f"{what}: one message naming it", len(lines) == 1 and all(w in lines[0] for w in words), err)
    check(f"{what}: no table", out == "", out)


with tempfile.TemporaryDirectory() as tmp:
    missing = os.path.join(tmp, "nowhere")
    refused("kernels, missing folder", [missing], [f"'{missing}/flat_rounded.prof'", "cannot open profile"])
    refused("sweep, missing folder", ["--sweep", missing], [f"'{missing}/jaeger2002_fem.scene'", "cannot open scene"])
    out = os.path.join(tmp, "trade")
    refused("trade, missing folder", ["--trade", out, missing], [f"'{missing}/flat_rounded.prof'", "cannot open"])
    check("trade, missing folder: its output folder is not made", not os.path.exists(out))
    # a folder with one of trade's two profiles: the other is named
    part = os.path.join(tmp, "part")
    os.mkdir(part)
    shutil.copy(os.path.join(src, "profiles", "flat_rounded.prof"), part)
    refused("trade, power.prof missing", ["--trade", out, part], [f"'{part}/power.prof'", "cannot open profile"])
    check("trade, power.prof missing: its output folder is not made", not os.path.exists(out))
    # a folder where a profile is a folder
    os.mkdir(os.path.join(part, "power.prof"))
    refused("trade, power.prof a folder", ["--trade", out, part], [f"'{part}/power.prof'"])
    profiles = os.path.join(src, "profiles")
    refused("POINTS too small", [profiles, "5"], ["POINTS", "'5'"])
    refused("POINTS not a number", [profiles, "1e3x"], ["POINTS", "'1e3x'"])
    refused("unknown option", ["--bogus"], ["unknown arguments"])
    refused("trade, two folders", ["--trade", out, profiles, profiles], ["one PROFILES_DIR"])

report()
