#!/usr/bin/env python3
"""Every C++ source of the library, the command-line program and the fuzz targets compiles with
clang++ too (what tools/fuzz.sh and tools/sanitize.sh build with): each compile command of the
build's compile_commands.json run again by clang++ with -fsyntax-only, on all cores. GCC accepts
some code clang refuses (a lambda capturing a structured binding, before C++20); without this
check the fuzz build broke unseen.

Run by meson: check_clang.py BUILD_DIR SOURCE_DIR. Prints 'N passed, N failed'.
"""
import concurrent.futures
import json
import os
import shlex
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
clang = shutil.which("clang++")
check("clang++ is installed (tools/install-deps.sh: clang)", clang is not None)
if clang is None:
    report()
commands = json.load(open(os.path.join(build, "compile_commands.json")))
wanted = [c for c in commands if os.path.normpath(os.path.join(c["directory"], c["file"])).startswith(
    tuple(os.path.join(src, d) + os.sep for d in ("src", "tools", "python", "tests" + os.sep + "fuzz")))]
check("the compile commands name the sources", len(wanted) > 40, str(len(wanted)))


def syntax_only(c):
    args = shlex.split(c["command"])
    out, skip = [clang, "-fsyntax-only", "-Wno-unknown-warning-option"], False
    for a in args[1:]:
        if skip:
            skip = False
        elif a in ("-o", "-MF", "-MQ", "-MT"):
            skip = True
        elif a not in ("-MD", "-c", "-fdiagnostics-color=always") and not a.startswith("-fcx-fortran-rules"):
            out.append(a)
    p = subprocess.run(out, cwd=c["directory"], capture_output=True, text=True)
    return c["file"], p.returncode, p.stderr


with concurrent.futures.ThreadPoolExecutor(os.cpu_count() or 2) as pool:
    for name, rc, err in pool.map(syntax_only, wanted):
        check(f"clang++ reads {os.path.relpath(os.path.join(build, name), src)}", rc == 0, err[:4000])
report()
