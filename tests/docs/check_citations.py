"""Every citation of docs/theory.md in the project names a section that exists.

Usage: check_citations.py SOURCE_ROOT. Citations read `theory.md §N` (several: `theory.md §2, §6`);
a section is a heading `## §N ...` of docs/theory.md. Also fails on the old form `THEORY N`, which
pointed at a file outside the repository.
"""
import os
import re
import subprocess
import sys

root = sys.argv[1]
theory = os.path.join(root, "docs", "theory.md")
with open(theory, encoding="utf-8") as f:
    sections = set(re.findall(r"^## §(\d+) ", f.read(), flags=re.M))
try:
    files = subprocess.run(["git", "-C", root, "ls-files"], capture_output=True, text=True, check=True).stdout.split()
except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file under the root
    files = [os.path.relpath(os.path.join(d, n), root) for d, _, ns in os.walk(root) for n in ns
             if not d.startswith(os.path.join(root, "build"))]
cite = re.compile(r"theory\.md((?:(?:,| and)? *§\d+)+)")
old = re.compile(r"\bTHEORY(?:\.md)?`? (?:sections? )?\d")
problems, count = [], 0
for name in files:
    if name == "tests/docs/check_citations.py":
        continue
    try:
        with open(os.path.join(root, name), encoding="utf-8") as f:
            lines = f.readlines()
    except (UnicodeDecodeError, OSError):
        continue
    for number, line in enumerate(lines, 1):
        for m in cite.finditer(line):
            for n in re.findall(r"§(\d+)", m.group(1)):
                count += 1
                if n not in sections:
                    problems.append(f"{name}:{number}: cites theory.md §{n}, which has no such section")
        if old.search(line):
            problems.append(f"{name}:{number}: an old THEORY citation (cite theory.md §N)")
for p in problems:
    print(p)
print(f"{count} citations of {len(sections)} sections checked, {len(problems)} problems")
sys.exit(1 if problems or count == 0 else 0)
