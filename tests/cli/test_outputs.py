#!/usr/bin/env python3
"""Every `-o` keeps what punchline did not write (include/punchline/output.hpp): `run` replaces a
folder only when it is a previous punchline output holding nothing else (or, with --force, a flat
folder), never a file, a device, a link, the current folder or a parent of it; `eval -o` and
`export -o` replace a file only when punchline wrote it (or with --force); outputs appear whole or
not at all, also when the run is stopped by a signal.

Run by meson: test_outputs.py PUNCHLINE_EXE SOURCE_DIR. Prints 'N passed, N failed'.
"""
import hashlib
import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
profile = os.path.join(src, "profiles", "flat_rounded.prof")


def run(*args, cwd=None):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def digest(path):
    """Type and content of everything at path, to tell whether it was touched."""
    st = os.lstat(path)
    if stat.S_ISDIR(st.st_mode):
        return {n: digest(os.path.join(path, n)) for n in sorted(os.listdir(path))}
    if stat.S_ISREG(st.st_mode):
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    return stat.S_IFMT(st.st_mode)


def leftovers(folder):
    return [n for n in os.listdir(folder) if ".tmp-" in n]


SCENE = f"""profile = "{profile}"
[material]
E = 1000
nu = 0.3
rigid_punch = true
[[normal]]
contact = 12.4
[[output]]
field = "pressure"
steps = [1]
line = [-7, 7, 5]
"""

with tempfile.TemporaryDirectory() as tmp:
    scene = os.path.join(tmp, "s.scene")
    with open(scene, "w") as f:
        f.write(SCENE)

    # existing things that are not punchline's: refused with exit 2, untouched
    notes = os.path.join(tmp, "notes.txt")
    with open(notes, "w") as f:
        f.write("my notes\n")
    own = os.path.join(tmp, "olddir")
    os.mkdir(own)
    with open(os.path.join(own, "mine.txt"), "w") as f:
        f.write("mine\n")
    fifo = os.path.join(tmp, "fifo")
    os.mkfifo(fifo)
    link = os.path.join(tmp, "link")
    os.symlink(own, link)
    for what, path, says in [("a file", notes, "is not a folder"), ("a user's folder", own, "not a punchline output"),
                             ("a fifo", fifo, "is not a folder"), ("a link to a folder", link, "is not a folder")]:
        before = digest(path)
        rc, out, err = run("run", scene, "-o", path)
        check(f"run -o {what}: refused", rc == 2 and says in err and path in err, err)
        check(f"run -o {what}: untouched", digest(path) == before)
    for what, path in [("a file", notes), ("a fifo", fifo), ("a link", link)]:
        before = digest(path)
        rc, out, err = run("run", scene, "-o", path, "--force")
        check(f"run -o {what} --force: still refused", rc == 2 and digest(path) == before, err)
    check("refusals leave no temporaries", leftovers(tmp) == [], str(os.listdir(tmp)))

    # the current folder and its parents, from inside a scratch folder
    inner = os.path.join(tmp, "inner")
    os.mkdir(inner)
    with open(os.path.join(inner, "keep.txt"), "w") as f:
        f.write("keep\n")
    before = digest(tmp)
    for path in [".", "..", inner + "/", "./"]:
        for force in ([], ["--force"]):
            rc, out, err = run("run", scene, "-o", path, *force, cwd=inner)
            check(f"run -o {path} {force}: refused", rc == 2 and "current folder" in err, err)
    check("-o . and -o ..: nothing changed", digest(tmp) == before)

    # a folder holding the scene is never replaced
    rc, out, err = run("run", scene, "-o", tmp, "--force", cwd="/")
    check("-o the scene's own folder: refused", rc == 2 and "contains the input" in err and digest(tmp) == before, err)

    # a previous output is replaced; one with a user's file in it is not; --force replaces flat folders
    out_dir = os.path.join(tmp, "p.out")
    rc, out, err = run("run", scene, "-o", out_dir)
    man = json.load(open(os.path.join(out_dir, "manifest.json"))) if rc == 0 else {}
    check("new output folder", rc == 0 and sorted(os.listdir(out_dir)) == ["manifest.json", "pressure_step1.csv"], err)
    check("the manifest lists its files", man.get("generator") == "punchline" and
          sorted(man.get("files", [])) == ["manifest.json", "pressure_step1.csv"], str(man))
    rc, out, err = run("run", scene, "-o", out_dir)
    check("a previous output is replaced", rc == 0 and leftovers(tmp) == [], err)
    with open(os.path.join(out_dir, "analysis.txt"), "w") as f:
        f.write("the user's own file\n")
    before = digest(out_dir)
    rc, out, err = run("run", scene, "-o", out_dir)
    check("an output holding a user's file is refused", rc == 2 and "analysis.txt" in err and digest(out_dir) == before,
          err)
    rc, out, err = run("run", scene, "-o", out_dir, "--force")
    check("--force replaces it", rc == 0 and sorted(os.listdir(out_dir)) == ["manifest.json", "pressure_step1.csv"],
          err)
    tree = os.path.join(tmp, "tree")
    os.makedirs(os.path.join(tree, "sub"))
    rc, out, err = run("run", scene, "-o", tree, "--force")
    check("--force never replaces a folder with subfolders", rc == 2 and "subfolders" in err and
          os.path.isdir(os.path.join(tree, "sub")), err)
    empty = os.path.join(tmp, "empty")
    os.mkdir(empty)
    rc, out, err = run("run", scene, "-o", empty)
    check("an empty folder is used", rc == 0 and "manifest.json" in os.listdir(empty), err)

    # an output that cannot be written: its own status (5), before any work
    t0 = time.time()
    rc, out, err = run("run", scene, "-o", os.path.join(notes, "sub"))
    check("unwritable output folder: exit 5", rc == 5 and "cannot" in err and notes in err, err)

    # eval -o and export -o: written whole; an existing file only when punchline wrote it
    csv = os.path.join(tmp, "f.csv")
    args = ["eval", profile, "--field", "force", "--at", "12", "-o", csv]
    rc, out, err = run(*args)
    check("eval -o", rc == 0 and out == "" and open(csv).read().startswith("a,force\n"), err)
    rc, out, err = run(*args)
    check("eval -o an existing CSV needs --force", rc == 2 and "--force" in err, err)
    rc, out, err = run(*args, "--force")
    check("eval -o --force", rc == 0, err)
    before = digest(notes)
    for to in ["cpp", "python", "json", "latex"]:
        target = os.path.join(tmp, "export." + to)
        rc1, _, err1 = run("export", profile, "--to", to, "-o", target)
        rc2, _, err2 = run("export", profile, "--to", to, "-o", target)
        check(f"export --to {to} -o twice: replaces its own file", rc1 == 0 and rc2 == 0, err1 + err2)
        rc, out, err = run("export", profile, "--to", to, "-o", notes)
        check(f"export --to {to} -o a user's file: refused", rc == 2 and digest(notes) == before, err)
    rc, out, err = run("export", profile, "--to", "latex", "--standalone", "-o", os.path.join(tmp, "export.latex"))
    check("a standalone document replaces an export", rc == 0, err)
    rc, out, err = run("export", profile, "--to", "cpp", "-o", fifo, "--force")
    check("export -o a fifo: refused even with --force", rc == 2 and stat.S_ISFIFO(os.lstat(fifo).st_mode), err)
    copy = os.path.join(tmp, "copy.prof")
    with open(profile) as f, open(copy, "w") as g:
        g.write(f.read())
    before = digest(copy)
    rc, out, err = run("export", copy, "--to", "cpp", "-o", copy, "--force")
    check("export -o its own input: refused", rc == 2 and "is the input" in err and digest(copy) == before, err)
    check("file outputs leave no temporaries", [n for n in os.listdir(tmp) if ".tmp-" in n] == [], str(os.listdir(tmp)))

    # punchline's own files are told by an exact mark (the hash of what follows the first line): a
    # user's file that mentions punchline, a JSON of theirs with "generator": "punchline", or an
    # export edited since, is refused without --force; an export as written is replaced
    target = os.path.join(tmp, "mark.hpp")
    rc, _, err = run("export", profile, "--to", "cpp", "-o", target)
    first = open(target).readline() if rc == 0 else ""
    check("an export's first line carries the mark", rc == 0 and "[punchline-output:" in first, first)
    for what, text in [("a first line that names punchline", "// notes about punchline, by punchline users\n"),
                       ("a JSON with generator punchline", '{"generator": "punchline", "mine": true}\n'),
                       ("an export edited after", first + "// my edit\n"),
                       ("a copied mark over other text", first + "int mine;\n")]:
        victim = os.path.join(tmp, "victim.out")
        with open(victim, "w") as f:
            f.write(text)
        before = digest(victim)
        rc, _, err = run("export", profile, "--to", "cpp", "-o", victim)
        check(f"export -o {what}: refused", rc == 2 and "not written by punchline" in err and
              digest(victim) == before, err)
    rc, _, err = run("export", profile, "--to", "cpp", "-o", target)
    check("export -o its own unedited file: replaced", rc == 0, err)
    for to in ["json", "python", "latex"]:
        t = os.path.join(tmp, "mark." + to)
        rc1, _, err1 = run("export", profile, "--to", to, "-o", t)
        rc2, _, err2 = run("export", profile, "--to", to, "-o", t)
        check(f"export --to {to}: marked, replaced", rc1 == 0 and rc2 == 0, err1 + err2)
    check("the marked JSON export is JSON", json.load(open(os.path.join(tmp, "mark.json")))["punchline_output"]
          .startswith("punchline-output:"))

    # a replaced file or folder keeps its mode
    for mode in (0o600, 0o640):
        os.chmod(target, mode)
        rc, _, err = run("export", profile, "--to", "cpp", "-o", target)
        check(f"a replaced file of mode {mode:o} keeps it", rc == 0 and stat.S_IMODE(os.stat(target).st_mode) == mode,
              err + oct(os.stat(target).st_mode))
    os.chmod(out_dir, 0o700)
    rc, _, err = run("run", scene, "-o", out_dir)
    check("a replaced folder of mode 700 keeps it", rc == 0 and stat.S_IMODE(os.stat(out_dir).st_mode) == 0o700,
          err + oct(os.stat(out_dir).st_mode))

    # long names: a destination of up to 255 bytes is written (its temporary's name is cut to fit);
    # a longer one is exit 5 with the path, not an internal error
    for n in (234, 250, 255):
        name = os.path.join(tmp, "n" * (n - 4) + ".csv")
        rc, _, err = run("eval", profile, "--set", "a=12.4", "--field", "pressure", "--at", "0", "-o", name)
        check(f"a {n}-character file name: written", rc == 0 and os.path.isfile(name), err)
        os.remove(name)
    folder = os.path.join(tmp, "d" * 250)
    rc, _, err = run("run", scene, "-o", folder)
    check("a 250-character folder name: written", rc == 0 and os.path.isfile(os.path.join(folder, "manifest.json")),
          err)
    shutil.rmtree(folder, ignore_errors=True)
    for cmd in (["eval", profile, "--set", "a=12.4", "--field", "pressure", "--at", "0", "-o"],
                ["export", profile, "--to", "cpp", "-o"], ["run", scene, "-o"]):
        long_name = os.path.join(tmp, "x" * 300)
        rc, _, err = run(*cmd, long_name)
        check(f"{cmd[0]} -o a 300-character name: exit 5 naming it", rc == 5 and "File name too long" in err and
              "x" * 300 in err and "internal error" not in err, err)

    # the temporaries of a process that was killed (SIGKILL leaves them) are removed by the next
    # write beside them once a minute old; a young one, or one a live process holds, stays
    dead_folder = os.path.join(tmp, "p.out.tmp-AbCdEf")
    dead_file = os.path.join(tmp, ".f.csv.tmp-0123456789abcdef")
    young = os.path.join(tmp, "p.out.tmp-YoUnG1")
    held = os.path.join(tmp, "p.out.tmp-HeLd01")
    for d in (dead_folder, young, held):
        os.mkdir(d)
        open(os.path.join(d, "pressure_step1.csv"), "w").write("x\n")
    open(dead_file, "w").write("half a CSV\n")
    for old in (dead_folder, dead_file, held):
        os.utime(old, (time.time() - 120, time.time() - 120))
    import fcntl
    lock = os.open(held, os.O_RDONLY)
    fcntl.flock(lock, fcntl.LOCK_EX)
    rc1, _, err1 = run("run", scene, "-o", out_dir)
    rc2, _, err2 = run("eval", profile, "--field", "force", "--at", "12", "-o", csv, "--force")
    check("a dead process's temporaries are removed", rc1 == 0 and rc2 == 0 and not os.path.exists(dead_folder) and
          not os.path.exists(dead_file), err1 + err2 + str(os.listdir(tmp)))
    check("a young temporary and a held one stay", os.path.isdir(young) and os.path.isdir(held))
    os.close(lock)
    shutil.rmtree(young)
    shutil.rmtree(held)

    # sweep --force replaces the CSV it names, never a sidecar or figures folder of the user's
    fem = os.path.join(src, "profiles", "jaeger2002_fem.scene")
    study = os.path.join(tmp, "study.csv")
    open(study, "w").write("the user's table\n")
    sidecar = os.path.join(tmp, "study.json")
    open(sidecar, "w").write('{"generator": "punchline", "notes": "mine"}\n')
    before = digest(sidecar)
    rc, _, err = run("sweep", fem, "--vary", "R=60,80", "--report", "force", "-o", study, "--force")
    check("sweep -o --force: a sidecar of the user's is refused", rc == 2 and "--force applies to" in err and
          digest(sidecar) == before and open(study).read() == "the user's table\n", err)
    os.remove(sidecar)
    rc, _, err = run("sweep", fem, "--vary", "R=60,80", "--report", "force", "-o", study, "--force")
    rc2, _, err2 = run("sweep", fem, "--vary", "R=60,80", "--report", "force", "-o", study)
    check("sweep: its own CSV, sidecar and figures replaced without --force", rc == 0 and rc2 == 0, err + err2)
    with open(study, "a") as f:
        f.write("1,2,3\n")  # the user added a row: no longer as punchline wrote it
    rc, _, err = run("sweep", fem, "--vary", "R=60,80", "--report", "force", "-o", study)
    check("sweep: a CSV edited since is refused without --force", rc == 2 and "--force" in err, err)

    # files the system will not let the user read or write: exit 5 naming the path, for every command
    # (as root every permission is granted: the commands run as nobody, by setpriv)
    nobody = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", exe]
    as_nobody = os.geteuid() == 0 and shutil.which("setpriv") and subprocess.run(
        nobody + ["--version"], capture_output=True, cwd="/").returncode == 0  # the build may be out of its reach
    if as_nobody:
        closed = os.path.join(tmp, "closed")
        os.mkdir(closed, 0o700)
        shutil.copy(profile, os.path.join(closed, "p.prof"))
        shutil.copy(scene, os.path.join(closed, "s.scene"))
        table_scene = os.path.join(closed, "t.scene")
        open(table_scene, "w").write(SCENE + '[[table]]\nfield = "pressure"\nsteps = [1]\nx = [0]\n')
        os.chmod(tmp, 0o755)
        hidden_prof, hidden_scene = os.path.join(closed, "p.prof"), os.path.join(closed, "s.scene")
        for cmd in (["derive", hidden_prof], ["check", hidden_prof, "--at", "12.4"],
                    ["eval", hidden_prof, "--set", "a=12.4", "--field", "pressure", "--at", "0"],
                    ["export", hidden_prof, "--to", "cpp"],
                    ["plot", hidden_prof, "--set", "a=12.4", "--field", "pressure", "--at=0:1:3", "-o", "/tmp/np"],
                    ["run", hidden_scene, "-o", "/tmp/nobody.out"],
                    ["sweep", hidden_scene, "--vary", "normal.1.contact=12,12.4", "-o", "/tmp/nobody.csv"],
                    ["table", table_scene, "-o", "/tmp/nobody.table"]):
            p = subprocess.run(nobody + cmd, capture_output=True, text=True, timeout=600, cwd="/")
            check(f"{cmd[0]} of a file nobody may read: exit 5 naming it", p.returncode == 5 and
                  "Permission denied" in p.stderr and closed in p.stderr and "internal" not in p.stderr,
                  str(p.returncode) + p.stderr)
        p = subprocess.run(nobody + ["eval", profile, "--set", "a=12.4", "--field", "pressure", "--at", "0", "-o",
                                     os.path.join(closed, "sub", "out.csv")], capture_output=True, text=True,
                           timeout=600, cwd="/")
        check("-o inside a folder nobody may enter: exit 5 naming it", p.returncode == 5 and
              "Permission denied" in p.stderr and closed in p.stderr, str(p.returncode) + p.stderr)
        shutil.rmtree(closed)
    else:
        print("SKIP unreadable inputs and outputs: needs root, setpriv, and a build that user nobody can run")

    # a run stopped by a signal: the earlier output intact, no temporary left
    slow = os.path.join(tmp, "slow.scene")
    with open(slow, "w") as f:
        f.write(SCENE.replace("[material]", 'backend = "exact"\n[material]', 1) +
                '[[output]]\nfield = "stress"\nsteps = [1]\ngrid = { x = [-8, 8, 60], z = [-6, -0.5, 60] }\n')
    rc, out, err = run("run", scene, "-o", out_dir)
    before = digest(out_dir)
    for sig in (signal.SIGTERM, signal.SIGINT):
        p = subprocess.Popen([exe, "run", slow, "-o", out_dir], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        deadline = time.time() + 60
        while not leftovers(tmp) and time.time() < deadline and p.poll() is None:
            time.sleep(0.05)
        time.sleep(1.0)
        started = bool(leftovers(tmp)) and p.poll() is None
        p.send_signal(sig)
        p.communicate(timeout=60)
        check(f"{signal.Signals(sig).name}: the run was under way", started)
        check(f"{signal.Signals(sig).name}: dies of the signal", p.returncode == -sig, str(p.returncode))
        check(f"{signal.Signals(sig).name}: earlier output intact", digest(out_dir) == before)
        check(f"{signal.Signals(sig).name}: no temporary left", leftovers(tmp) == [], str(os.listdir(tmp)))

    # a signal ignored when punchline started (nohup, a background job of a script) stays ignored:
    # the run goes on through it, and a later signal that is not ignored still cleans up
    for sig in (signal.SIGHUP, signal.SIGINT):
        name = signal.Signals(sig).name
        p = subprocess.Popen([exe, "run", slow, "-o", out_dir], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             preexec_fn=lambda s=sig: signal.signal(s, signal.SIG_IGN))
        deadline = time.time() + 60
        while not leftovers(tmp) and time.time() < deadline and p.poll() is None:
            time.sleep(0.05)
        p.send_signal(sig)
        time.sleep(1.5)
        check(f"{name} ignored at start: the run goes on", p.poll() is None, str(p.returncode))
        p.send_signal(signal.SIGTERM)
        p.communicate(timeout=60)
        check(f"{name} ignored at start: SIGTERM still stops it, cleaned up", p.returncode == -signal.SIGTERM and
              leftovers(tmp) == [] and digest(out_dir) == before, str(p.returncode) + str(os.listdir(tmp)))
    # and in the children: a compiler started under nohup ignores SIGHUP too
    probe = os.path.join(tmp, "probe-cxx")
    seen = os.path.join(tmp, "sigign.txt")
    with open(probe, "w") as f:
        f.write(f"#!/bin/sh\ngrep SigIgn /proc/$$/status > '{seen}'\nexit 1\n")
    os.chmod(probe, 0o755)
    edited = os.path.join(tmp, "edited.prof")
    with open(profile) as f, open(edited, "w") as g:
        g.write(f.read() + "# edited: compiled at run time\n")
    env = dict(os.environ, PUNCHLINE_CXX=probe, PUNCHLINE_CACHE=os.path.join(tmp, "probe-cache"))
    subprocess.run([exe, "eval", edited, "--set", "a=12.4", "--field", "pressure", "--at", "0"], env=env,
                   capture_output=True, preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))
    mask = int(open(seen).read().split()[1], 16) if os.path.exists(seen) else 0
    check("SIGHUP ignored at start: ignored by the compiler too", mask & (1 << (signal.SIGHUP - 1)) != 0, hex(mask))
    shutil.rmtree(os.path.join(tmp, "probe-cache"), ignore_errors=True)

report()
