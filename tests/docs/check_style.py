"""The project's files keep its layout: lines of at most 120 characters, C++ as clang-format
has it.

Usage: check_style.py SOURCE_ROOT. Text files are every file git tracks or would (new files not
ignored: they are checked before they are committed) but the fuzzers' regression inputs (arbitrary
bytes by design); a Markdown table row is exempt (it cannot be wrapped). The C++ check runs
`clang-format --dry-run -Werror` with the project's .clang-format (tools/format.sh applies it);
without clang-format it is skipped with a message.
"""
import os
import shutil
import subprocess
import sys

LIMIT = 120
root = sys.argv[1]
try:
    files = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard"],
                           capture_output=True, text=True, check=True).stdout.split()
except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file but the build folders
    files = [os.path.relpath(os.path.join(d, n), root) for d, _, ns in os.walk(root) for n in ns
             if not os.path.relpath(d, root).startswith(("build", ".git"))]
problems = []
for name in files:
    if name.startswith("tests/fuzz/regressions/") or not os.path.isfile(os.path.join(root, name)):
        continue  # arbitrary bytes; or deleted, not yet committed
    try:
        with open(os.path.join(root, name), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if name.endswith(".md") and line.startswith("|"):
                    continue  # a Markdown table row cannot be wrapped
                if len(line.rstrip("\n")) > LIMIT:
                    problems.append(f"{name}:{number}: {len(line.rstrip())} characters (at most {LIMIT})")
    except UnicodeDecodeError:  # a binary file (a figure)
        continue
cpp = [n for n in files if n.endswith((".cpp", ".hpp", ".h"))]
clang_format = shutil.which("clang-format")
if clang_format is None:
    print("clang-format not found: the C++ layout is not checked (tools/install-deps.sh installs it)")
else:
    run = subprocess.run([clang_format, "--dry-run", "-Werror", "--style=file"] + cpp, cwd=root,
                         capture_output=True, text=True)
    if run.returncode != 0:
        unformatted = sorted({line.split(":")[0] for line in run.stderr.splitlines() if ": error:" in line})
        problems += [f"{n}: not as clang-format has it (bash tools/format.sh)" for n in unformatted]
for p in problems:
    print(p)
print(f"{len(files)} files, {len(cpp)} of them C++: {len(problems)} problems")
sys.exit(1 if problems else 0)
