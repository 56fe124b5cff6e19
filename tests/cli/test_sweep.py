#!/usr/bin/env python3
"""`punchline sweep SCENE --vary ...` (include/punchline/sweep.hpp), the paper's scene as a parameter
study: each point's load history equals the same scene run alone (`punchline run`, the exact backend's
history); forces given are reached; the peak pressure is at least the maximum of a dense line of
`eval pressure` and within its resolution of it; the maximum von Mises stress is at least the maximum
of a dense grid of `eval stress` over the same box and of a fine grid around the point reported, and
equals `eval stress` there; points that are not admissible are rows with the reason; threads do not
change a byte; a structural parameter derives once per value; bad requests are usage errors naming the
option; an existing file punchline did not write is refused and kept.

With MPI (the third argument 'mpi'): the same study under `mpirun -np 2`, both schedules, writes the
same bytes as one process, and a refused destination is one message and exit status 2.

Run by meson: test_sweep.py PUNCHLINE_EXE SOURCE_DIR [mpi|no-mpi]. Prints 'N passed, N failed'.
"""
import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
with_mpi = len(sys.argv) > 3 and sys.argv[3] == "mpi"
scene = os.path.join(src, "profiles", "jaeger2002_fem.scene")
profile = os.path.join(src, "profiles", "flat_rounded.prof")
work = tempfile.mkdtemp(prefix="punchline-sweep-test-")


def run(*args, cwd=work):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=900, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def sweep(*args):
    rc, out, err = run("sweep", *args)
    check(f"sweep {' '.join(args)} runs", rc == 0, err)
    return out, err


def table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))


def eval_csv(field, at, sets):
    args = ["eval", profile, "--field", field, "--backend", "compiled", f"--at={at}"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    if field == "stress":
        args += ["--plane", "strain"]
    rc, out, err = run(*args)
    check(f"eval {field} at {at[:40]} runs", rc == 0, err)
    return list(csv.DictReader(io.StringIO(out)))


def scene_variant(name, replace, profile_file="flat_rounded.prof"):
    """The paper's scene with some lines replaced, beside a copy of its profile."""
    folder = os.path.join(work, name)
    os.makedirs(folder, exist_ok=True)
    shutil.copy(os.path.join(src, "profiles", profile_file), folder)
    with open(scene) as f:
        text = f.read()
    for old, new in replace:
        check(f"{name}: the scene has {old!r}", old in text)
        text = text.replace(old, new)
    path = os.path.join(folder, "scene.scene")
    with open(path, "w") as f:
        f.write(text)
    return path


# --- the study of the issue: R and friction at step 5 -------------------------------------------
study = os.path.join(work, "study.csv")
out, err = sweep(scene, "--vary", "R=60,80", "--vary", "friction=0.3,0.5", "--step", "5", "--report",
                 "force,tforce,contact,stick,peak_pressure,max_von_mises", "-o", study)
rows = table(study)
check("4 points", len(rows) == 4, str(len(rows)))
check("columns", list(rows[0].keys()) == ["R", "friction", "force", "tforce", "contact", "stick", "peak_pressure",
                                          "peak_pressure_x", "max_von_mises", "max_von_mises_x", "max_von_mises_z",
                                          "admissible"], str(list(rows[0].keys())))
check("the first axis slowest", [(r["R"], r["friction"]) for r in rows] ==
      [("60", "0.3"), ("60", "0.5"), ("80", "0.3"), ("80", "0.5")])
check("all admissible", all(r["admissible"] == "yes" for r in rows))
with open(os.path.join(work, "study.json")) as f:
    side = json.load(f)
check("sidecar: generator, command, scene", side["generator"] == "punchline" and "sweep" in side["command"]
      and side["scene"] == scene, str(side)[:200])
check("sidecar: varied values", side["varied"] == [{"name": "R", "values": ["60", "80"]},
                                                   {"name": "friction", "values": ["0.3", "0.5"]}])
check("sidecar: step 5 tangential", side["step"] == {"number": 5, "kind": "tangential"})
figures = os.path.join(work, "study.figures")
with open(os.path.join(figures, "manifest.json")) as f:
    fig = json.load(f)
check("a figure per quantity", [x["quantity"] for x in fig["figures"]] == side["report"])
if shutil.which("gnuplot"):
    for x in fig["figures"]:
        png = os.path.join(figures, x["quantity"] + ".png")
        check(f"{x['quantity']}.png drawn", x["png"] and os.path.getsize(png) > 1000)

# each point's history against the scene run alone
for r in rows:
    variant = scene_variant(f"R{r['R']}_f{r['friction']}", [("R = 80 ", f"R = {r['R']} "),
                                                           ("friction = 0.5", f"friction = {r['friction']}")])
    folder = os.path.join(work, f"alone_{r['R']}_{r['friction']}")
    rc, _, e = run("run", variant, "-o", folder)
    check("the scene alone runs", rc == 0, e)
    with open(os.path.join(folder, "manifest.json")) as f:
        step = json.load(f)["steps"][4]
    for col, key in [("force", "P"), ("tforce", "Q"), ("contact", "a"), ("stick", "astar")]:
        check(f"R={r['R']} f={r['friction']}: {col} as the scene run alone",
              close(float(r[col]), float(step[key]), 1e-12), f"{r[col]} vs {step[key]}")

# the peak pressure against a dense line; the maximum von Mises stress against dense grids
for r in rows:
    sets = {"R": r["R"], "a": r["contact"], "astar": r["stick"], "f": r["friction"], "nu": "0.4999"}
    a = float(r["contact"])
    line = eval_csv("pressure", f"{-a / 2}:{a / 2}:20001", {"R": r["R"], "a": r["contact"]})
    top = max(float(x["pressure"]) for x in line)
    peak = float(r["peak_pressure"])
    check(f"R={r['R']}: peak pressure >= the dense line's", peak >= top * (1 - 1e-13), f"{peak} {top}")
    check(f"R={r['R']}: and within its resolution", peak - top <= 1e-6 * peak, f"{peak} {top}")
    at = eval_csv("pressure", r["peak_pressure_x"], {"R": r["R"], "a": r["contact"]})
    check("the peak pressure is p at its x", close(float(at[0]["pressure"]), peak, 1e-14))
    vm = float(r["max_von_mises"])
    x0 = -a / 2
    grid = eval_csv("stress", f"{x0 - a / 2}:{x0 + 1.5 * a}:241,{-a}:{-1e-9 * a}:121", sets)
    gmax = max(float(x["von_mises"]) for x in grid)
    check(f"R={r['R']} f={r['friction']}: max von Mises >= a 241 x 121 grid's", vm >= gmax * (1 - 1e-12),
          f"{vm} {gmax}")
    check("and within that grid's resolution", vm - gmax <= 0.05 * vm, f"{vm} {gmax}")
    xm, zm, h = float(r["max_von_mises_x"]), float(r["max_von_mises_z"]), 0.005 * a
    fine = eval_csv("stress", f"{xm - h}:{xm + h}:41,{max(zm - h, -a)}:{min(zm + h, -1e-9 * a)}:41", sets)
    fmax = max(float(x["von_mises"]) for x in fine)
    check("max von Mises >= a fine grid's around it", vm >= fmax * (1 - 1e-9), f"{vm} {fmax}")
    here = eval_csv("stress", f"{r['max_von_mises_x']}:{r['max_von_mises_z']}", sets)
    check("the maximum is von Mises at its point", close(float(here[0]["von_mises"]), vm, 1e-13))

# --- forces given, and points that are not admissible --------------------------------------------
forced = os.path.join(work, "forced.csv")
sweep(scene, "--vary", "normal.3.force=40,60", "--step", "3", "-o", forced)
for r in table(forced):
    check("P(a) = the force given", close(float(r["force"]), float(r["normal.3.force"]), 1e-12), str(r))
    p = eval_csv("force", r["contact"], {})
    check("eval force at the solved contact", close(float(p[0]["force"]), float(r["normal.3.force"]), 1e-12))
bad = os.path.join(work, "bad.csv")
sweep(scene, "--vary", "tangential.1.force=10,1000", "--vary", "R=-5,80", "--step", "4", "-o", bad)
rows = {(r["tangential.1.force"], r["R"]): r for r in table(bad)}
check("an admissible point", rows[("10", "80")]["admissible"] == "yes")
check("Q beyond f P: the punch slides", "slides" in rows[("1000", "80")]["admissible"], str(rows[("1000", "80")]))
check("R < 0: non-physical", "non-physical" in rows[("10", "-5")]["admissible"], str(rows[("10", "-5")]))
check("no numbers where not admissible", rows[("1000", "80")]["force"] == "" and rows[("10", "-5")]["tforce"] == "")

# --- threads, structural parameters ---------------------------------------------------------------
one, two = os.path.join(work, "one.csv"), os.path.join(work, "two.csv")
sweep(scene, "--vary", "R=40:120:9", "--vary", "friction=0.2:0.6:3", "--threads", "1", "-o", one)
sweep(scene, "--vary", "R=40:120:9", "--vary", "friction=0.2:0.6:3", "--threads", "2", "-o", two)
with open(one, "rb") as f1, open(two, "rb") as f2:
    check("1 thread and 2 threads: the same bytes", f1.read() == f2.read())
if with_mpi:
    mpirun = ["mpirun", "--oversubscribe", "-np", "2"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    # OpenMPI does not free what MPI_Init allocates (its plugins' tables, some in plugins unloaded at
    # exit): under tools/sanitize.sh the ranks run without LeakSanitizer (ASan and UBSan stay on); the
    # same study runs with it in one process above
    mpi_env = dict(os.environ)
    if "detect_leaks=1" in mpi_env.get("ASAN_OPTIONS", ""):
        mpi_env["ASAN_OPTIONS"] += ":detect_leaks=0"
    with open(one, "rb") as f:
        want = f.read()
    with open(os.path.join(work, "one.json")) as f:
        want_side = f.read()
    for schedule in ["queue", "blocks"]:
        path = os.path.join(work, f"mpi_{schedule}.csv")
        p = subprocess.run(mpirun + [exe, "sweep", scene, "--vary", "R=40:120:9", "--vary", "friction=0.2:0.6:3",
                                     "--threads", "1", "--schedule", schedule, "-o", path],
                           capture_output=True, text=True, timeout=900, cwd=work, env=mpi_env)
        check(f"mpirun -np 2 ({schedule}) runs", p.returncode == 0, p.stdout + p.stderr)
        check(f"mpirun ({schedule}): 2 ranks", "on 2 ranks" in p.stdout and p.stdout.count("swept") == 1, p.stdout)
        with open(path, "rb") as f:
            check(f"mpirun ({schedule}): the same bytes as one process", f.read() == want)
        with open(os.path.join(work, f"mpi_{schedule}.json")) as f:
            got = json.load(f)
        # (and its mark, the hash of the rest, which holds the command)
        differ = ("command", "files", "punchline_output")
        same = {k: v for k, v in json.loads(want_side).items() if k not in differ}
        check(f"mpirun ({schedule}): the same sidecar but the command and names",
              {k: v for k, v in got.items() if k not in differ} == same)
    kept = os.path.join(work, "kept.csv")
    with open(kept, "w") as f:
        f.write("mine\n")
    p = subprocess.run(mpirun + [exe, "sweep", scene, "--vary", "R=60,80", "-o", kept], capture_output=True,
                       text=True, timeout=900, cwd=work, env=mpi_env)
    check("mpirun: a refused destination, exit 2", p.returncode == 2, p.stdout + p.stderr)
    check("mpirun: said once", p.stderr.count("--force") == 1, p.stderr)
    # an error every rank finds: rank 0 says it before any rank exits (mpirun ends the job at the first)
    bad = os.path.join(work, "bad.scene")
    with open(bad, "w") as f:
        f.write('profile = "no-such.prof"\n')
    p = subprocess.run(mpirun + [exe, "sweep", bad, "--vary", "R=60,80", "-o", os.path.join(work, "bad.csv")],
                       capture_output=True, text=True, timeout=900, cwd=work, env=mpi_env)
    check("mpirun: a scene error, exit 3", p.returncode == 3, p.stdout + p.stderr)
    check("mpirun: the scene error said once", p.stderr.count("no-such.prof' not found") == 1, p.stderr)
    with open(kept) as f:
        check("mpirun: the file kept", f.read() == "mine\n")
power_scene = scene_variant("power", [('profile = "flat_rounded.prof"', 'profile = "power.prof"'),
                                      ("c = 10 ", "C = 0.02 "), ("R = 80 ", "alpha = 1.5 ")], "power.prof")
with open(power_scene) as f:
    text = f.read()
# a power law with one square edge: one normal step by force, no tangential steps or outputs beyond it
text = text[:text.index("# normal steps")] + "[[normal]]\nforce = 20\n"
with open(power_scene, "w") as f:
    f.write(text)
pw = os.path.join(work, "power.csv")
out, _ = sweep(power_scene, "--vary", "alpha=1.5,2.5", "--vary", "C=0.02,0.03", "-o", pw)
check("a structural parameter derives once per value", "derived 2 times" in out, out)
with open(os.path.join(work, "power.json")) as f:
    check("sidecar: the derivations", json.load(f)["derivations"] == ["alpha = 1.5", "alpha = 2.5"])
for r in table(pw):
    check(f"power alpha={r['alpha']}: the force reached", close(float(r["force"]), 20, 1e-12), str(r))
    check("a square edge: the peak pressure is infinite there", r["peak_pressure"] == "inf"
          and float(r["peak_pressure_x"]) == 0, str(r))

# figures: a quantity infinite at every point (the square edge) has none, and says so; the folder
# holds only what its manifest lists, so the same command runs again
figures = os.path.join(work, "power.figures")
with open(os.path.join(figures, "manifest.json")) as f:
    manifest = json.load(f)
entry = {e["quantity"]: e for e in manifest["figures"]}
check("no figure of an infinite quantity", entry["peak_pressure"]["png"] is None
      and not os.path.exists(os.path.join(figures, "peak_pressure.png")), str(entry))
check("the others drawn", entry["force"]["png"] == "force.png"
      and os.path.getsize(os.path.join(figures, "force.png")) > 0, str(entry))
check("the folder holds what the manifest lists", sorted(os.listdir(figures)) == sorted(manifest["files"]),
      f"{sorted(os.listdir(figures))} {manifest['files']}")
out, err = sweep(power_scene, "--vary", "alpha=1.5,2.5", "--vary", "C=0.02,0.03", "-o", pw)
check("and says why", "no figure of peak_pressure" in err, err)
# a gnuplot that fails after opening its PNG: no PNG is left, and the next run replaces the folder
fake = os.path.join(work, "failing-gnuplot.sh")
with open(fake, "w") as f:
    f.write('#!/bin/sh\n: > "$(basename "$1" .gp).png"\necho "broken gnuplot" >&2\nexit 1\n')
os.chmod(fake, 0o755)
for attempt in (1, 2):
    p = subprocess.run([exe, "sweep", power_scene, "--vary", "C=0.02,0.03", "-o", pw], capture_output=True,
                       text=True, timeout=900, cwd=work, env=dict(os.environ, PUNCHLINE_GNUPLOT=fake))
    check(f"a failing gnuplot, run {attempt}: the sweep still writes", p.returncode == 0, p.stderr)
    check(f"run {attempt}: says so", "broken gnuplot; their data and scripts are in" in p.stderr, p.stderr)
    check(f"run {attempt}: no PNG left", not any(n.endswith(".png") for n in os.listdir(figures)),
          str(os.listdir(figures)))

# --- errors -------------------------------------------------------------------------------------
for args, code, words in [
    (["--vary", "Rr=1,2"], 2, "did you mean 'R'"),
    (["--vary", "E=900,1000"], 2, "does not enter"),
    (["--vary", "R=1:2"], 2, "three parts"),
    (["--vary", "R=1:2:1"], 2, ">= 2"),
    (["--vary", "R=1,x"], 2, "'x' is not a number"),
    (["--vary", "R=1,1"], 2, "twice"),
    (["--vary", "R=1,2,3,2"], 2, "the value 2 twice"),
    (["--vary", "R=5:5:3"], 2, "the value 5 twice"),
    # bounded before any value is made (an O(N^2) check of 2e7 values hung here)
    (["--vary", "R=40:120:20000001"], 2, "N = 20000001 is more than the 10000000 points a sweep takes"),
    (["--vary", "R=1,2", "--vary", "parameters.R=3"], 2, "varied twice"),
    (["--vary", "R=1,2", "--step", "9"], 2, "has 6 steps"),
    (["--vary", "R=1,2", "--step", "3", "--report", "tforce"], 2, "needs a [[tangential]]"),
    (["--vary", "R=1,2", "--report", "peak_presure"], 2, "did you mean 'peak_pressure'"),
    (["--vary", "tangential.3.stick=1,2", "--step", "5"], 2, "after the reported step"),
    (["--vary", "normal.4.force=1,2"], 2, "has 3 [[normal]] steps"),
    (["--vary", "material.punch.E=1,2"], 2, "is rigid"),
]:
    t0 = time.time()
    rc, _, e = run("sweep", scene, *args, "-o", os.path.join(work, "never.csv"))
    check(f"{args}: exit {code}, at once", rc == code and time.time() - t0 < 30, f"{rc} {e}")
    check(f"{args}: says {words!r}", words in e, e)
    check(f"{args}: writes nothing", not os.path.exists(os.path.join(work, "never.csv")))

# Poisson's ratio in plane stress changes no reported quantity: refused, like a parameter that does
# not enter
plane_stress = scene_variant("plane-stress", [('plane = "strain"', 'plane = "stress"')])
rc, _, e = run("sweep", plane_stress, "--vary", "material.nu=0.2,0.3", "-o", os.path.join(work, "never.csv"))
check("material.nu in plane stress: exit 2", rc == 2, f"{rc} {e}")
check("and says why", "in plane stress the compliance is 2/E" in e, e)
check("writes nothing", not os.path.exists(os.path.join(work, "never.csv")))

# an existing file punchline did not write is kept; its own output is replaced
theirs = os.path.join(work, "theirs.csv")
with open(theirs, "w") as f:
    f.write("precious\n")
rc, _, e = run("sweep", scene, "--vary", "R=60,80", "-o", theirs)
check("a file punchline did not write: refused", rc == 2 and "force" in e, e)
with open(theirs) as f:
    check("and kept", f.read() == "precious\n")
rc, _, e = run("sweep", scene, "--vary", "R=60,80", "--report", "force", "-o", study)
check("its own output: replaced without --force", rc == 0, e)
check("with the new rows", len(table(study)) == 2 and list(table(study)[0].keys()) == ["R", "force", "admissible"])

shutil.rmtree(work)
report()
