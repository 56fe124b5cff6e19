#!/usr/bin/env python3
"""`import punchline` (python/punchline_module.cpp): the reference values of theory.md §4 through the
module on its three backends; every field against `punchline eval`, digit for digit; arrays of 1e6
points and their shapes; derive, export, check and run_scene; every exception type; the GIL
released while it works; and README's example, run as a doctest.

    test_module.py PUNCHLINE_EXE SOURCE_DIR      (PYTHONPATH: the folder of the built module)
"""
import doctest
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings

import numpy as np

import punchline

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402
from fretting_reference import hertz_cycle_energy  # noqa: E402

exe, src = sys.argv[1], sys.argv[2]


def prof(name):
    return os.path.join(src, "profiles", name)


def cli(*args):
    r = subprocess.run([exe, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return [line.split(",") for line in r.stdout.strip().split("\n")]


def close(got, want, tol):
    got, want = np.asarray(got, dtype=complex), np.asarray(want, dtype=complex)
    return bool(np.all(np.abs(got - want) <= tol * np.maximum(np.abs(want), 1e-300)))


# theory.md §4: the rounded flat punch, A = 0.7, R = 3, b = 1.2 (profiles/rounded.prof), a = 2
rounded = punchline.Profile.from_file(prof("rounded.prof"))
check("parameters", rounded.parameters == {"A": 0.7, "R": 3.0, "b": 1.2}, rounded.parameters)
P1, K0 = "0.615546585334911363658991004153", "0.15131921059410696787535"
xs = np.array([0.3, 1.0, 1.5, 1.9])
p1 = [0.305410547172963, 0.245077435357078, 0.321697445976095, 0.176299477988365]
w = np.array([3 - 1j, 1 - 0.5j])
phi = [-0.0203939049083 + 0.0379084868304j, -0.0999790344295 + 0.0102850346303j]
for backend, tol in [("compiled", 1e-14), ("quadrature", 1e-12), ("exact", 1e-14)]:
    r = rounded.eval("force", [2], backend=backend)
    check(f"{backend}: P1", close(r["force"], float(P1), tol), r)
    r = rounded.eval("edge", [2], backend=backend)
    check(f"{backend}: K0", close(r["k_left"], float(K0), tol), r)
    r = rounded.eval("pressure", xs, a=2, backend=backend)
    check(f"{backend}: p1(a, x)", close(r["pressure"], p1, 1e-13), r)
    r = rounded.eval("potential", w, a=2, backend=backend)
    check(f"{backend}: phi_p1(a, w)", close(r["re_phi"] + 1j * r["im_phi"], phi, 1e-11), r)
exact = rounded.eval("force", [2], backend="exact", digits=30)
check("exact: P1 to 30 digits", exact["force_text"][0] == "6.15546585334911363658991004153e-01", exact)
check("exact: text beside the doubles", exact["force"].dtype == np.float64 and exact["force_text"].shape == (1,))

# every field, the module's values = the CLI's, digit for digit (both are the library's Evaluation)
flat = punchline.Profile.from_file(prof("flat_rounded.prof"))
cases = [
    ("dforce", "9:12:4", {}),
    ("force", "10.8,11.6,12.4", {}),
    ("pressure", "-6.2:6.2:9", {"a": "12.4"}),
    ("edge", "10.8,12.4", {}),
    ("frame", "11.6", {}),
    ("potential", "-8:8:3,-2:-1:2", {"a": "12.4"}),
    ("dpotential", "7:7.5:2,-0.1:-0.01:2", {"a": "12.4"}),
    ("traction", "-6:6:7", {"a": "12.4", "astar": "10.8", "f": "0.5"}),
    ("tforce", "10.8,11.6", {"a": "12.4", "f": "0.5"}),
    ("uz", "-9:9:7", {"a": "12.4", "xref": "0"}),
    ("ux", "-9:9:7", {"a": "12.4", "astar": "11.6", "f": "0.5", "xref": "0", "nu": "0.3"}),
    ("stress", "-7:7:5,-3:-0.5:3", {"a": "12.4", "astar": "11.6", "f": "0.5", "nu": "0.3"}),
]
for backend in ["compiled", "exact"]:
    for field, at, values in cases:
        sets = [a for k, v in values.items() for a in ("--set", f"{k}={v}")]
        rows = cli("eval", prof("flat_rounded.prof"), "--field", field, f"--at={at}", "--backend", backend, *sets)
        header, rows = rows[0], rows[1:]
        columns = list(zip(*rows))
        point = field in ("potential", "dpotential", "stress")
        at_values = np.array([float(x) for x in columns[0]])
        if point:
            at_values = at_values + 1j * np.array([float(z) for z in columns[1]])
        r = flat.eval(field, at_values, backend=backend, **{k: v for k, v in values.items()})
        inputs = 2 if point else 1
        same = True
        for c, (name, cells) in enumerate(zip(header, columns)):
            if backend == "exact" and c >= inputs:
                same &= list(r[name + "_text"]) == list(cells)
            else:  # 17 digits: the double itself
                same &= np.array_equal(r[name], np.array([float(v) for v in cells]))
        check(f"{backend} {field}: the CLI's values", same, (header, rows[:2], {k: v[:2] for k, v in r.items()}))

# arrays: 1e6 points through the block kernels, any shape, the points' shape kept
half = np.linspace(0, 6.2, 500_001)
x = np.concatenate([-half[::-1], half[1:]])  # 1e6 + 1 points, exactly mirrored
r = flat.eval("pressure", x, a=12.4)
p, scale = r["pressure"], np.max(r["pressure"])
check("1e6 points", p.shape == x.shape and np.all(np.isfinite(p)) and np.all(p >= 0) and p[0] == 0 and p[-1] == 0)
sample = x[::100_000]
# a point's value does not depend on the others evaluated with it (the same SIMD lanes, bit for bit)
check("1e6 points: the values of a short list",
      np.array_equal(p[::100_000], flat.eval("pressure", sample, a=12.4)["pressure"]))
check("1e6 points: the values one by one",
      all(np.array_equal(p[i:i + 1], flat.eval("pressure", x[i:i + 1], a=12.4)["pressure"])
          for i in range(0, x.size, 99_991)))
# (within 1e-12 of the scale, the bound of the compiled backend: p has an infinite slope at the edges)
check("symmetric punch, symmetric pressure", np.max(np.abs(p - p[::-1])) <= 1e-12 * scale)
grid = np.linspace(-7, 7, 15)[None, :] + 1j * np.linspace(-3, -0.5, 6)[:, None]
r = flat.eval("stress", grid, a=12.4, nu=0.3)
check("a grid keeps its shape", r["von_mises"].shape == (6, 15) and r["x"].shape == (6, 15), r["von_mises"].shape)
check("grid = its rows", np.array_equal(r["sigma_z"][2], flat.eval("stress", grid[2], a=12.4, nu=0.3)["sigma_z"]))
check("values by float or text: 12.4 is 12.4", np.array_equal(flat.eval("force", [12.4])["force"],
                                                                flat.eval("force", ["12.4"])["force"]))
check("a float value reads as its decimal", flat.eval("pressure", [1], a=12.4, backend="exact")["pressure_text"][0] ==
      flat.eval("pressure", [1], a="12.4", backend="exact")["pressure_text"][0])

# derive, export, check
d = flat.derive()
check("derive: text", "p'(s)" in d["text"] and d["text"].startswith("profile "), d["text"][:200])
check("derive: latex", "\\begin{align" in d["latex"], d["latex"][:200])
check("derive: json", set(d["json"]["fields"]) >= {"pressure", "force", "potential"}, list(d["json"]))
check("derive: json states the tangential fields after any history (the memory's rule)",
      "sum_j omega_j pressure(w_j, x)" in d["json"].get("tangential", {}).get("traction", ""), d["json"].keys())
check("derive at other values", flat.derive(R=40)["json"]["parameters"]["R"] == "40")
code = flat.export("python", fields=["pressure"])
namespace = {}
exec(compile(code, "flat_rounded_export.py", "exec"), namespace)
check("export: the NumPy module's pressure", close(namespace["pressure"](12.4, sample - 0),
                                                   flat.eval("pressure", sample, a=12.4)["pressure"], 1e-13))
check("export: C++", "namespace mine" in flat.export("cpp", namespace="mine"))
# derive's and export's text: the same bytes from call to call in one process (other profiles read
# in between made GiNaC order the terms otherwise) and as the command line prints them
texts = []
for k in range(3):
    punchline.Profile.from_text(open(prof("rounded.prof")).read() + f"# copy {k}\n", f"copy{k}.prof").derive()
    texts.append((flat.export("cpp"), flat.export("json"), flat.derive()["text"]))
cli_text = [subprocess.run([exe, *args], capture_output=True, text=True).stdout for args in (
    ["export", prof("flat_rounded.prof"), "--to", "cpp"], ["export", prof("flat_rounded.prof"), "--to", "json"],
    ["derive", prof("flat_rounded.prof")])]
check("export() and derive(): the same bytes on every call", texts[0] == texts[1] == texts[2])
check("export() and derive(): the command line's bytes", list(texts[0]) == cli_text)
check("check", len(flat.check([10.8, 12.4])) == 2 and "separation" in flat.check([12.4])[0])
check("check: one length, or an array", len(flat.check(12.4)) == 1 and len(flat.check(np.array([11.6, 12.4]))) == 2)
check("paths as pathlib.Path", punchline.Profile.from_file(pathlib.Path(prof("rounded.prof"))).parameters ==
      rounded.parameters)

# from text: the shipped profile's text finds its built-in kernels; another name in errors
with open(prof("rounded.prof")) as f:
    text = f.read()
mine = punchline.Profile.from_text(text, "mine.prof")
check("from_text", np.array_equal(mine.eval("force", [2])["force"], rounded.eval("force", [2])["force"]))


# errors: the CLI's messages as Python exceptions
def raises(cls, f, says):
    try:
        f()
    except cls as e:
        return says in str(e) or print(f"{cls.__name__}: {e}")
    except Exception as e:  # noqa: BLE001
        print(f"expected {cls.__name__}, got {type(e).__name__}: {e}")
        return False
    print(f"expected {cls.__name__}, nothing raised")
    return False


try:
    punchline.Profile.from_text("param c = 10\ngap = rounded(b, R)\n", "bad.prof")
    check("ProfileError", False)
except punchline.ProfileError as e:
    where = (e.file, e.line, e.column)
    check("ProfileError: file, line, column", where == ("bad.prof", 2, 15), where)
    check("ProfileError: message", "unknown name 'b'" in e.message and str(e).startswith("bad.prof:2:15:"), str(e))
check("a missing file", raises(punchline.UsageError, lambda: punchline.Profile.from_file("nope.prof"),
                               "cannot open profile 'nope.prof'"))
check("unknown field", raises(ValueError, lambda: flat.eval("presure", [1], a=12.4), "unknown --field 'presure'"))
check("unknown parameter", raises(punchline.UsageError, lambda: flat.eval("pressure", [1], a=12.4, RR=3),
                                  "did you mean 'R'"))
check("a <= 0", raises(ValueError, lambda: flat.eval("pressure", [1], a=-1), "must be > 0"))
check("a bool", raises(ValueError, lambda: flat.eval("pressure", [1], a=True), "not a bool"))
check("a missing value", raises(ValueError, lambda: flat.eval("traction", [1], a=12.4), "needs astar"))
check("real points in the body", raises(ValueError, lambda: flat.eval("stress", [1.0], a=12.4, nu=0.3), "complex"))
check("z >= 0", raises(ValueError, lambda: flat.eval("stress", [1 + 1j], a=12.4, nu=0.3), "z must be < 0"))
check("complex points on the surface", raises(ValueError, lambda: flat.eval("pressure", [1 - 1j], a=12.4), "real"))
check("digits not an int", raises(ValueError, lambda: flat.eval("pressure", [1], a=12.4, digits=20.5), "an int"))
check("backend not a name", raises(ValueError, lambda: flat.eval("pressure", [1], a=12.4, backend=3), "backend"))
check("an exact point in the air", raises(ValueError, lambda: flat.eval("stress", [1 + 1j], a=12.4, nu=0.3,
                                                                        backend="exact"), "z must be < 0"))
check("no points", raises(ValueError, lambda: flat.eval("pressure", [], a=12.4), "at least one"))
check("digits on compiled", raises(ValueError, lambda: flat.eval("pressure", [1], a=12.4, backend="compiled",
                                                                 digits=30), "--digits <= 17"))
check("NotAdmissible", raises(punchline.NotAdmissible, lambda: flat.eval("pressure", [1], a=9), ""))
check("NotAdmissible: check", raises(punchline.NotAdmissible, lambda: flat.check([9]), ""))
# a profile remembers the contacts it found admissible, by parameter values and a
again = punchline.Profile.from_file(prof("flat_rounded.prof"))
first = again.eval("pressure", sample, a=11.6)["pressure"]
check("a contact checked once: the same values",
      np.array_equal(again.eval("pressure", sample, a=11.6)["pressure"], first))
check("other parameter values: checked again", raises(punchline.NotAdmissible,
                                                      lambda: again.eval("pressure", [1], a=11.6, c=12), "a = 11.6"))
check("not admissible: every time", raises(punchline.NotAdmissible, lambda: flat.eval("pressure", [1], a=9), ""))
check("export --to", raises(ValueError, lambda: flat.export("pdf"), "--to must be"))
# a double route that overflows is never a silent NaN or inf: those points are evaluated exactly
# (with a warning), and a value beyond the doubles' range is refused
exact_big = float(flat.eval("pressure", [0.5], a=1e154, backend="exact")["pressure"][0])
with warnings.catch_warnings(record=True) as said:
    warnings.simplefilter("always")
    big = flat.eval("pressure", [0.5, 6], a=1e154)["pressure"]
check("a = 1e154: the exact backend's values, with a warning", close(big, [exact_big, exact_big], 1e-15) and
      any("overflowed at 2 points" in str(w.message) for w in said), f"{big} {[str(w.message) for w in said]}")
for a in (1e308, 10**400):
    check(f"a = {a!s:.6}: refused, not NaN", raises(punchline.UsageError, lambda: flat.eval("pressure", [0.5], a=a),
                                                   "beyond the range of doubles"))
check("errors share a base", issubclass(punchline.NotAdmissible, punchline.Error) and
      issubclass(punchline.OutputError, OSError))

with tempfile.TemporaryDirectory() as tmp:
    scene = os.path.join(tmp, "s.scene")
    with open(scene, "w") as f:
        f.write(f'profile = "{prof("flat_rounded.prof")}"\n[material]\nE = 1000\nnu = 0.3\nrigid_punch = true\n'
                '[[normal]]\ncontact = 12.4\n[[output]]\nfield = "pressure"\nsteps = [1]\nline = [-7, 7, 5]\n')
    out = os.path.join(tmp, "s.out")
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        m = punchline.run_scene(pathlib.Path(scene), pathlib.Path(out))
    check("run_scene: its warning", [w.category for w in said] == [punchline.Warning] and
          "Dundurs' beta" in str(said[0].message), [str(w.message) for w in said])
    check("run_scene: the manifest", m["folder"] == out and os.path.isfile(os.path.join(out, "manifest.json")), m)
    check("run_scene: its files", any(f.endswith(".csv") for f in os.listdir(out)), os.listdir(out))
    mine = os.path.join(tmp, "mine")
    os.mkdir(mine)
    with open(os.path.join(mine, "notes.txt"), "w") as f:
        f.write("mine\n")
    check("run_scene: a user's folder is refused", raises(punchline.Error, lambda: punchline.run_scene(scene, mine), "")
          and os.listdir(mine) == ["notes.txt"])

    blocked = os.path.join(mine, "notes.txt", "s.out")  # under a file: cannot be made
    check("run_scene: OutputError",
          raises(punchline.OutputError, lambda: punchline.run_scene(scene, blocked), "notes.txt"))

# no compiler: CompileError where the compiled backend is asked for, the exact one (and a warning) where not
with tempfile.TemporaryDirectory() as cache:
    saved = {k: os.environ.get(k) for k in ("PUNCHLINE_CXX", "PUNCHLINE_CACHE")}
    os.environ.update(PUNCHLINE_CXX="/bin/false", PUNCHLINE_CACHE=cache)
    cosine = punchline.Profile.from_text("param R = 20\nparam A = 0.001\nframe x0 = -a/2\nedges smooth smooth\n"
                                         "gap = R*(1 - cos(x/R))\n", "cosine.prof")
    check("CompileError", raises(punchline.CompileError, lambda: cosine.eval("force", [6], backend="compiled"), ""))
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        r = cosine.eval("force", [6])
    check("no compiler: the exact backend, with a warning", "force_text" in r and len(said) == 1 and
          "using the exact backend instead" in str(said[0].message), [str(w.message) for w in said])
    for k, v in saved.items():
        if v is None:
            del os.environ[k]
        else:
            os.environ[k] = v

# the GIL is released while the engine works: Python runs beside a 20-digit evaluation
done = {}
worker = threading.Thread(target=lambda: done.update(r=flat.eval("stress", grid[:2, :6], a=12.4, nu=0.3,
                                                                  backend="exact")))
spins = 0
worker.start()
while worker.is_alive():
    spins += 1
worker.join()
check("GIL released", spins > 10000 and done["r"]["von_mises"].shape == (2, 6), spins)
results = [None, None]
threads = [threading.Thread(target=lambda i=i: results.__setitem__(i, flat.eval("force", [10.8 + i]))) for i in (0, 1)]
for t in threads:
    t.start()
for t in threads:
    t.join()
alone = [flat.eval("force", [10.8 + i])["force"][0] for i in (0, 1)]
check("two threads, one engine", [r["force"][0] for r in results] == alone)

# Ctrl-C stops a long exact evaluation at its next point (2000 stress points at 30 digits: minutes)
slow = np.linspace(-7, 7, 100)[None, :] + 1j * np.linspace(-3, -0.5, 20)[:, None]
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
started = time.perf_counter()
try:
    flat.eval("stress", slow, a=12.4, nu=0.3, backend="exact", digits=30)
    check("Ctrl-C", False, "not interrupted")
except KeyboardInterrupt:
    check("Ctrl-C: KeyboardInterrupt within seconds", time.perf_counter() - started < 30, time.perf_counter() - started)
check("after Ctrl-C, the next request runs", flat.eval("force", [12.4])["force"][0] > 0)

# Profile.history: a fretting cycle of a Hertz cylinder written as text (not a shipped profile), against
# Mindlin and Deresiewicz in closed form and the energy as traction times slip (fretting_reference.py)
A, R, a, f = 2 * (1 - 0.4999 ** 2) / 1000, 40.0, 4.0, 0.5
hertz = punchline.Profile.from_text(f"param A = {A!r}\nparam R = 40\nframe x0 = -a/2\nedges smooth smooth\n"
                                    "gap = sympower(2, 1/(2*R))\n", "hertz.prof")
P = np.pi * a * a / (8 * A * R)
Q1 = 0.7 * f * P
h = hertz.history([{"contact": a}, {"tangential": Q1}, {"tangential": 0.2 * f * P}, {"tangential": -Q1},
                   {"tangential": Q1}], friction=f)
check("history: a step each, forces as given", len(h) == 5 and close(h.forces["Q"], [0, Q1, 0.2 * f * P, -Q1, Q1],
                                                                       1e-12), h.forces)


def hertz_p(s, x):
    return np.sqrt(np.maximum(s * s / 4 - x * x, 0)) / (A * R)


def hertz_width(force):
    return np.sqrt(8 * A * R * force / np.pi)


c1, c2 = hertz_width(P - Q1 / f), hertz_width(P - (Q1 - 0.2 * f * P) / (2 * f))
x = np.linspace(-2.1, 2.1, 85)
ref = f * (hertz_p(a, x) - hertz_p(c1, x)) - 2 * f * (hertz_p(a, x) - hertz_p(c2, x))
for backend, bound in (("compiled", 1e-11), ("exact", 1e-11)):
    q = h.eval("traction", x, step=3, backend=backend)["traction"]
    check(f"history.eval traction, step 3 ({backend}): Mindlin-Deresiewicz to {bound:g} of f p0",
          np.max(np.abs(q - ref)) < bound * f * hertz_p(a, 0), np.max(np.abs(q - ref)))
z = h.zones[2]
check("history.zones: reverse slip, stick to c2/2, reverse slip", [k["kind"] for k in z] == ["slip", "stick", "slip"]
      and z[0]["direction"] == -1 and abs(z[1]["x_right"] - c2 / 2) < 1e-12 * a, z)
W = hertz_cycle_energy(A, R, a / 2, f, Q1)
e = h.energy
check("history.energy: step 5 closes the cycle from step 2, int q ds to 1e-11",
      len(e) == 1 and e[0]["from_step"] == 2 and e[0]["to_step"] == 5 and abs(e[0]["energy"] - W) < 1e-11 * W, (e, W))
w = 1.5 - 0.6j + np.array([[0, 0.3], [-0.2j, -0.2 - 0.1j]])
sc = h.eval("stress", w, step=4, nu=0.4999)
se = h.eval("stress", w, step=4, nu=0.4999, backend="exact")
check("history.eval stress (any shape): compiled = exact to 1e-11", sc["von_mises"].shape == (2, 2) and
      all(np.max(np.abs(sc[k] - se[k])) < 1e-11 * np.max(np.abs(se["von_mises"])) for k in
          ("sigma_x", "sigma_z", "tau_xz", "von_mises")), (sc, se))
check("history.memory: step 3 has +f then -f", h.memory[2]["coefficients"] == [f, -f], h.memory[2])
check("history: |Q| >= f P is NotAdmissible naming the step",
      raises(punchline.NotAdmissible, lambda: hertz.history([{"contact": a}, {"tangential": 1.1 * f * P}], friction=f),
             "step 2"))
check("history: a step's unknown key", raises(punchline.UsageError, lambda: hertz.history([{"contakt": a}], friction=f),
                                               "no entry 'contakt'"))
check("history: a first step without a normal load", raises(punchline.UsageError, lambda: hertz.history(
    [{"tangential": 1}], friction=f), "needs a normal load"))
check("history.eval: astar is the history's", raises(punchline.UsageError, lambda: h.eval("traction", [0], step=2,
                                                                                          astar=1), "history's"))
check("history.eval: a step beyond", raises(punchline.UsageError, lambda: h.eval("traction", [0], step=9),
                                            "5 steps"))
hR = hertz.history([{"contact": a}, {"tangential": Q1}], friction=f, R=40)
check("history.eval: a parameter the history was solved at cannot be given again",
      raises(punchline.UsageError, lambda: hR.eval("traction", [0], step=2, R=41), "R is already set (to 40)"))
# Profile.eval(memory=...): a memory written by hand (Mindlin-Deresiewicz's step 3), on both backends
for backend in ("compiled", "exact"):
    q = hertz.eval("traction", x, a=a, memory={"widths": [c1, c2, a], "coefficients": [f, -f]},
                   backend=backend)["traction"]
    check(f"Profile.eval(memory=) traction ({backend}): Mindlin-Deresiewicz to 1e-11 of f p0",
          np.max(np.abs(q - ref)) < 1e-11 * f * hertz_p(a, 0), np.max(np.abs(q - ref)))
for bad, says in (([c1, a], "dict of 'widths'"), ({"widths": [c2, c1, a], "coefficients": [f, -f]}, "must increase"),
                  ({"widths": [c1, np.inf], "coefficients": [f]}, "finite")):
    check(f"Profile.eval(memory={bad!r}): a UsageError",
          raises(punchline.UsageError, lambda: hertz.eval("traction", x, a=a, memory=bad), says))

# README's example, as a doctest
with open(os.path.join(src, "README.md")) as f:
    readme = f.read()
block = re.search(r"```pycon\n(.*?)```", readme, re.S)
check("README has a Python example", block is not None)
if block:
    cwd = os.getcwd()
    os.chdir(src)
    with warnings.catch_warnings():
        test = doctest.DocTestParser().get_doctest(block.group(1), {}, "README", "README.md", 0)
        runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
        runner.run(test)
    os.chdir(cwd)
    check("README's example", runner.failures == 0 and runner.tries > 3, runner.summarize())

report()
