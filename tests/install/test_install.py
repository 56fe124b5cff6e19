#!/usr/bin/env python3
"""The installed C++ library: `meson install` into a temporary folder, then a meson project outside
the tree (tests/install/consumer) built against it with dependency('punchline') through the
installed punchline.pc, and run on a shipped profile. Its exact and compiled pressures must be
what `punchline eval` prints, digit for digit; the installed headers must be the whole include/punchline folder.

The installed Python module must import from where `meson install` put it and give eval's doubles.

    test_install.py BUILD_DIR SOURCE_DIR PUNCHLINE_EXE PYTHON
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

build, src, exe = (os.path.abspath(p) for p in sys.argv[1:4])
python = sys.argv[4]


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        print(f"$ {' '.join(cmd)}\n{r.stdout}\n{r.stderr}")
    return r


def find(root, name):
    for d, _, files in os.walk(root):
        if name in files:
            return os.path.join(d, name)
    return None


with tempfile.TemporaryDirectory() as tmp:
    dest = os.path.join(tmp, "dest")
    r = run(["meson", "install", "-C", build, "--destdir", dest, "--no-rebuild", "--quiet"])
    check("meson install", r.returncode == 0)
    pc = find(dest, "punchline.pc")
    check("punchline.pc installed", pc is not None)
    if pc is None:
        report()
    # the .pc names the configured prefix: relocate it to where the files are (a copy)
    text = open(pc, encoding="utf-8").read()
    prefix = re.search(r"^prefix=(.*)$", text, re.M).group(1)
    pcdir = os.path.join(tmp, "pkgconfig")
    os.makedirs(pcdir)
    with open(os.path.join(pcdir, "punchline.pc"), "w", encoding="utf-8") as f:
        f.write(text.replace("prefix=" + prefix, "prefix=" + dest + prefix, 1))
    headers = os.path.dirname(find(dest, "compiled_backend.hpp") or "")
    check("every header of include/punchline installed",
          sorted(os.listdir(headers or tmp)) == sorted(os.listdir(os.path.join(src, "include", "punchline"))))

    env = dict(os.environ, PKG_CONFIG_PATH=pcdir)
    consumer = os.path.join(tmp, "consumer")
    r = run(["meson", "setup", consumer, os.path.join(src, "tests", "install", "consumer")], env=env)
    check("consumer configures with dependency('punchline')", r.returncode == 0)
    r = run(["ninja", "-C", consumer], env=env)
    check("consumer builds", r.returncode == 0)
    libdir = os.path.dirname(find(dest, "libpunchline.so"))
    profile = os.path.join(src, "profiles", "flat_rounded.prof")
    points = ["-6.1", "-5", "0", "5.5"]
    r = run([os.path.join(consumer, "consumer"), profile, "12.4"] + points,
            env=dict(os.environ, LD_LIBRARY_PATH=libdir))
    check("consumer runs", r.returncode == 0)
    rows = [line.split(",") for line in r.stdout.split()]
    check("one row per point", len(rows) == len(points), r.stdout)

    def cli(backend):
        out = run([exe, "eval", profile, "--set", "a=12.4", "--field", "pressure", "--at", ",".join(points),
                   "--backend", backend, "--digits", "20" if backend == "exact" else "17"]).stdout
        return [line.split(",")[1] for line in out.split()[1:]]

    for (x, ex, co), want_exact, want_compiled in zip(rows, cli("exact"), cli("compiled")):
        check(f"exact pressure at {x}: eval's digits", ex == want_exact, f"{ex} {want_exact}")
        check(f"compiled pressure at {x}: eval's double", co == want_compiled, f"{co} {want_compiled}")
    module = next((os.path.join(d, f) for d, _, fs in os.walk(dest) for f in fs
                   if f.startswith("punchline.") and f.endswith(".so")), None)
    check("the Python module installed", module is not None and "-packages" in module, module)
    if module:
        code = ("import punchline; print(','.join(repr(v) for v in punchline.Profile.from_file(%r)"
                ".eval('pressure', [%s], a=12.4)['pressure']))" % (profile, ",".join(points)))
        r = run([python, "-c", code], env=dict(os.environ, LD_LIBRARY_PATH=libdir, PYTHONPATH=os.path.dirname(module)),
                cwd=tmp)
        got = r.stdout.strip().split(",")
        check("installed module: eval's doubles", r.returncode == 0 and [float(v) for v in got] ==
              [float(v) for v in cli("compiled")], r.stdout + r.stderr)
    # the error path: a bad profile is an exception with the file and line, not a crash
    bad = os.path.join(tmp, "bad.prof")
    with open(bad, "w", encoding="utf-8") as f:
        f.write("param R = 3\ngap = hertz(Q)\n")
    r = subprocess.run([os.path.join(consumer, "consumer"), bad, "1", "0.5"], capture_output=True, text=True,
                       env=dict(os.environ, LD_LIBRARY_PATH=libdir))
    check("a bad profile: exit 1 with the file and line", r.returncode == 1 and "bad.prof:2" in r.stderr, r.stderr)
report()
