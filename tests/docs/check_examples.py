"""The commands the user's documents show run as shown, and README's Python example works.

Usage: check_examples.py PUNCHLINE SOURCE_ROOT. From README.md and docs/examples/README.md it takes
every indented command line that starts with `punchline` or `build/punchline` and names a shipped
file (`profiles/...`), joining lines continued with a backslash, and runs it in a temporary folder
(the profiles' paths made absolute, so outputs such as `-o fem.out` land there): each must exit 0
and write a CSV, a folder or a file. README's ```python block then runs against the module that its
quick start exported.
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])


def commands(path):
    with open(os.path.join(root, path), encoding="utf-8") as f:
        lines = f.read().split("\n")
    found, i = [], 0
    while i < len(lines):
        line = lines[i]
        if re.match(r"^    (build/)?punchline ", line) and "profiles/" in line:
            text = line.strip()
            while text.endswith("\\") and i + 1 < len(lines):
                i += 1
                text = text[:-1].rstrip() + " " + lines[i].strip()
            found.append(text)
        i += 1
    return found


with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ)
    for doc in ["README.md", os.path.join("docs", "examples", "README.md")]:
        cmds = commands(doc)
        check(f"{doc}: has commands", len(cmds) >= 4, str(cmds))
        for text in cmds:
            args = shlex.split(text)
            args = [exe] + [a.replace("profiles/", os.path.join(root, "profiles") + "/") for a in args[1:]]
            p = subprocess.run(args, cwd=tmp, capture_output=True, text=True, env=env, timeout=600)
            out = args[args.index("-o") + 1] if "-o" in args else None
            wrote = os.path.exists(os.path.join(tmp, out)) if out else p.stdout.strip() != ""
            check(f"{doc}: {text}", p.returncode == 0 and wrote, p.stderr[-2000:])
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), flags=re.S)
    check("README has a Python example", len(blocks) == 1, str(len(blocks)))
    for code in blocks:
        p = subprocess.run([sys.executable, "-c", code + "\nassert p.shape == x.shape and p.max() > 0\n"],
                           cwd=tmp, capture_output=True, text=True, timeout=600)
        check("README's Python example runs", p.returncode == 0, p.stderr[-2000:])
report()
