#!/usr/bin/env python3
"""Load histories of [[step]] entries (theory.md §12) against an independent boundary-element solver
(tests/support/bem_friction.py: piecewise-constant elements, the contact and stick sets found iteratively,
Coulomb's law stepped incrementally with its slip state), on three centred punches: the paper's
flat_rounded.prof (c = 10, R = 80), a Hertz cylinder written as the formula x^2/(2R), and a crowned punch
x^2/(2R) + C x^4; each through a fretting cycle, a proportional load below f, a normal increase under a
constant tangential load, and a proportional load above f. The solver alone is first held to Cattaneo and
Mindlin's closed form of the Hertz cylinder. Also the fretting cycles' Q-delta loops, and one history on the
exact back end (and its outputs against the compiled ones).

Run by meson: test_history_bem.py PUNCHLINE_EXE SOURCE_DIR (NumPy: meson's py_numeric interpreter).

Measured (meshes of N = 96, 192, 384 elements on [-0.6 a1, 0.6 a1], a1 the largest contact; errors of the
traction relative to f max p, of the pressure to max p, over all the steps of the 12 histories):
- the traction's L1 error (sum |dq| h over the contact / its length) falls as h^1.15 .. h^1.86 from N = 96 to
  384 (the paper's punch 1.49 .. 1.85, Hertz 1.15 .. 1.86, crowned 1.29 .. 1.67): up to 6.5e-3, 1.1e-3, 2.7e-3
  at N = 96 and 5.2e-4, 2.0e-4, 2.6e-4 at N = 384. Near each feature where p or q goes like a square root (the
  contact's ends, the stick zone's, the ends of the memory's widths) the error is O(sqrt h) over O(h), so the
  L1 error's order lies between 1 and 1.5 asymptotically (more where the features' O(h) shifts are small);
- the traction's largest error at the element centres 4% of the contact length away from the contact's ends:
  up to 0.52 sqrt(h / length) (5.8e-2 at N = 96, 1.5e-2 at N = 384), next to those features;
- 4% away from all of them: at most 2.2e-3 at N = 96, 3.4e-4 at 192, 1.1e-4 at 384, erratically (it follows
  where the features fall in their elements);
- contact and stick ends within 0.14 h, first order;
- the pressure 4% away from the edges: first order on the paper's punch (its curvature jumps at x = +-c/2:
  9.9e-3 .. 1.0e-3), about second order on the smooth ones (1.2e-4 .. 6.4e-6 Hertz, 1.2e-4 .. 7.9e-6 crowned);
- the fretting cycles' Q-delta loops (history.csv, at constant P): delta - delta(step 1) within 3.0e-5, 5.0e-6,
  2.2e-5 of the loop's amplitude at N = 96 and 1.6e-6, 5.3e-7, 2.7e-6 at N = 384 (h^1.5 .. h^2.1).
Cattaneo-Mindlin: contact and stick ends within 0.17 h, the traction's L1 error as h^1.5 .. h^1.8.
Run time: 20 to 35 s on two busy cores (the scenes two at a time beside the solver); 10 s more with a kernel cache
that has not seen the two new profiles.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402
import numpy as np  # noqa: E402
from bem_friction import solve_history  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
tmp = tempfile.mkdtemp(prefix="punchline-history-bem-test-")
verbose = os.environ.get("BEM_VERBOSE") == "1"
t_start = time.time()


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600, cwd=tmp)
    return p.returncode, p.stdout, p.stderr


def columns(path):
    rows = [line.strip().split(",") for line in open(path) if line[:1] in "-0123456789"]
    return np.array([[float(v) for v in r] for r in rows])


def write(name, text):
    with open(os.path.join(tmp, name), "w") as fh:
        fh.write(text)
    return name


E, NU, f = 1000, 0.4999, 0.5
A = 2 * (1 - NU ** 2) / E  # the material's compliance, which replaces the profile's A in a scene
MATERIAL = f'[material]\nE = {E}\nnu = {NU}\nrigid_punch = true\nplane = "strain"\nfriction = {f}\n'
CENTRED = "param E = 1000\nparam nu = 0.4999\nlet A = 2*(1 - nu^2)/E\nframe x0 = -a/2\nedges smooth smooth\n"
# name: (profile text, the gap z(x) for the BEM, the smaller contact a0, the largest a1)
PROFILES = {
    "flat_rounded": (open(os.path.join(src, "profiles", "flat_rounded.prof")).read(),
                     lambda x: np.where(np.abs(x) > 5, (np.abs(x) - 5) ** 2 / 160, 0.0), 11.0, 12.4),
    "hertz": (CENTRED + "param R = 50\ngap = x^2/(2*R)\n", lambda x: x ** 2 / 100, 5.0, 8.0),
    "crowned": (CENTRED + "param R = 100\nparam C = 2e-4\ngap = x^2/(2*R) + C*x^4\n",
                lambda x: x ** 2 / 200 + 2e-4 * x ** 4, 6.0, 10.0),
}
# N a multiple of 12: the edges of a1 (at 5/6 of the half window) fall on element boundaries at every mesh
MESHES = (96, 192, 384)
SUBSTEPS = 4  # per segment; the normal events (an element touches) split them further


# bounds: the measured errors' worst (in the comments) with a margin of about 2, at each mesh of MESHES
L1_BOUND = {"flat_rounded": (1.2e-2, 2.5e-3, 1e-3),  # 6.5e-3, 1.3e-3, 5.2e-4
            "hertz": (2e-3, 1.2e-3, 4e-4),  # 1.1e-3, 5.8e-4, 2.0e-4
            "crowned": (5e-3, 1.4e-3, 5e-4)}  # 2.7e-3, 7.1e-4, 2.6e-4
AWAY_BOUND = {"flat_rounded": (4e-3, 2.5e-4, 2.5e-4),  # 2.2e-3, 1.1e-4, 1.1e-4
              "hertz": (1e-3, 7e-4, 3e-5),  # 5.5e-4, 3.4e-4, 1.2e-5
              "crowned": (2.5e-3, 3e-4, 9e-5)}  # 1.3e-3, 1.4e-4, 4.5e-5
P_BOUND = {"flat_rounded": (2e-2, 8e-3, 2e-3),  # 9.9e-3, 4.2e-3, 1.0e-3
           "hertz": (2.5e-4, 4e-5, 1.3e-5),  # 1.2e-4, 2.1e-5, 6.4e-6
           "crowned": (2.5e-4, 6e-5, 1.6e-5)}  # 1.2e-4, 3.1e-5, 7.9e-6
ENDS_BOUND = 0.25  # in elements h: 0.14
EDGES_BOUND = 0.8  # times sqrt(h / the contact's length): 0.52
DELTA_BOUND = {"flat_rounded": 4e-6, "hertz": 1.5e-6, "crowned": 6e-6}  # 1.6e-6, 5.3e-7, 2.7e-6
RATE_MIN = {"flat_rounded": 1.3, "hertz": 1.0, "crowned": 1.1}  # L1, coarsest to finest mesh: 1.49, 1.15, 1.29


def histories(a0, a1, P0, P1):
    """name: [(the scene's step, its (P, Q) end)]"""
    Q1 = 0.8 * f * P1
    return {
        "fretting": [({"contact": a1}, (P1, 0)), ({"tangential": Q1}, (P1, Q1)), ({"tangential": -Q1}, (P1, -Q1)),
                     ({"tangential": Q1}, (P1, Q1))],
        # dQ/dP = 0.6 f: every new width sticks with g = 0.6 f, the first contact with 0
        "below_f": [({"contact": a0}, (P0, 0)),
                    ({"contact": a1, "tangential": 0.6 * f * (P1 - P0)}, (P1, 0.6 * f * (P1 - P0)))],
        # Mindlin at a0, then P rises at constant Q: the new widths stick with g = 0, nothing slips
        "normal_up": [({"contact": a0}, (P0, 0)), ({"tangential": 0.8 * f * P0}, (P0, 0.8 * f * P0)),
                      ({"contact": a1}, (P1, 0.8 * f * P0))],
        # dQ/dP = 0.85 f P1 / (P1 - P0) > f: slip from the edges as the contact grows
        "above_f": [({"contact": a0}, (P0, 0)), ({"contact": a1, "tangential": 0.85 * f * P1}, (P1, 0.85 * f * P1))],
    }


def centres(a1, N):
    W = 0.6 * a1
    h = 2 * W / N
    return (-W, W), h, -W + h * (np.arange(N) + 0.5)


def scene(profile, steps, a1, backend=""):
    text = f'profile = "{profile}"\n' + (f'backend = "{backend}"\n' if backend else "") + MATERIAL
    text += f"[history]\nxref = {10 * a1!r}\n"  # the datum of delta, the punch's displacement
    for s, _ in steps:
        text += "[[step]]\n" + "".join(f"{k} = {v!r}\n" for k, v in s.items())
    every = list(range(1, len(steps) + 1))
    for N in MESHES:  # the K-th output of a field writes FIELD_K_stepN.csv
        xs = ", ".join(repr(float(v)) for v in centres(a1, N)[2])
        for fld in ("pressure", "traction"):
            text += f'[[output]]\nfield = "{fld}"\nsteps = {every}\nx = [{xs}]\n'
    return text


# --- the solver alone: Cattaneo and Mindlin's Hertz cylinder -------------------------------------------------
# loading to Q1: c/l = sqrt(1 - Q1/(f P)); unloading to Q: c'/l = sqrt(1 - (Q1 - Q)/(2 f P)) and
# q = f (p(l) - p(c)) - 2 f (p(l) - p(c')), p(c) = sqrt(c^2 - x^2)/(A R) (half widths l, c, c')
R, l = 50.0, 4.0
P = math.pi * l * l / (2 * A * R)
Q1 = 0.7 * f * P
cm_steps = [(P, 0.0), (P, Q1), (P, 0.1 * f * P), (P, -0.4 * f * P)]


def hertz_p(c, x):
    return np.sqrt(np.maximum(c * c - x * x, 0)) / (A * R)


cm_l1 = []
for N in MESHES:
    window, h, x = centres(2 * l, N)
    res = solve_history(lambda x: x ** 2 / (2 * R), A, f, cm_steps, window, N, SUBSTEPS)
    c1 = l * math.sqrt(1 - Q1 / (f * P))
    errs, l1 = [], []
    for r, (_, Q) in zip(res[1:], cm_steps[1:]):
        if Q == Q1:
            c, q = c1, f * (hertz_p(l, x) - hertz_p(c1, x))
        else:
            c = l * math.sqrt(1 - (Q1 - Q) / (2 * f * P))
            q = f * (hertz_p(l, x) - hertz_p(c1, x)) - 2 * f * (hertz_p(l, x) - hertz_p(c, x))
        errs.append(max(abs(r["stick"][0] + c), abs(r["stick"][1] - c), abs(r["contact"][0] + l),
                        abs(r["contact"][1] - l)) / h)
        l1.append(np.abs(r["q"] - q).sum() * h / (f * hertz_p(l, 0) * 2 * l))
    cm_l1.append(l1)
    check(f"Cattaneo-Mindlin, N = {N}: the contact's ends and the stick zone's within 0.25 h of l, of "
          "c/l = sqrt(1 - Q/(f P)) and of c'/l = sqrt(1 - (Q1 - Q)/(2 f P))", max(errs) < ENDS_BOUND, errs)  # 0.17 h
    if verbose:
        print(f"Cattaneo-Mindlin N={N}: ends/h {np.round(errs, 3)}, L1 {np.array(l1)}")
rates = np.log(np.array(cm_l1[0]) / np.array(cm_l1[-1])) / math.log(MESHES[-1] / MESHES[0])
check("Cattaneo-Mindlin: the traction's L1 error falls at least as h^1.3 (measured h^1.5 .. h^1.8)",
      min(rates) > 1.3, rates)
check(f"Cattaneo-Mindlin: the traction's L1 error below 4e-4 at N = {MESHES[-1]} (measured 2.2e-4)",
      max(cm_l1[-1]) < 4e-4, cm_l1[-1])

# --- punchline against the solver -----------------------------------------------------------------------------
cases = []  # (profile, history, steps, a1)
for pname, (text, z, a0, a1) in PROFILES.items():
    write(pname + ".prof", text)
    rc, out, err = run("eval", pname + ".prof", "--field", "force", f"--at={a0!r},{a1!r}")
    check(f"{pname}: eval --field force", rc == 0, err)
    P0, P1 = [float(r.split(",")[1]) for r in out.strip().splitlines()[1:]]
    for hname, steps in histories(a0, a1, P0, P1).items():
        cases.append((pname, hname, steps, a1))
# the scenes run two at a time beside the solver, each profile's first before the others (a new profile's kernels
# take a few seconds to compile into the cache, once); one on the exact back end (its load history at the
# working precision: this one has no width to find by bisection, so it takes a second)
jobs = [(f"{p}_{h}", scene(p + ".prof", s, a1)) for p, h, s, a1 in cases]
jobs = jobs[::4] + [j for i, j in enumerate(jobs) if i % 4]
exact_steps = [s for p, h, s, _ in cases if (p, h) == ("hertz", "below_f")][0]
jobs.append(("hertz_below_f_exact", scene("hertz.prof", exact_steps, PROFILES["hertz"][3], "exact")))
pool = ThreadPoolExecutor(max_workers=2)
runs = {name: pool.submit(run, "run", write(name + ".scene", text), "-o", name) for name, text in jobs}
bem = {}
for pname, hname, steps, a1 in cases:
    z = PROFILES[pname][1]
    bem[pname, hname] = {N: solve_history(z, A, f, [pq for _, pq in steps], centres(a1, N)[0], N, SUBSTEPS,
                                          xref=10 * a1) for N in MESHES}

def compare(name, pname, steps, results, m):
    """Every step of one history at every mesh; returns the L1 errors {step: [per mesh]}."""
    l1s = {}
    for k, N in enumerate(MESHES):
        res, h = results[N], centres(PROFILES[pname][3], N)[1]
        sfx = "" if k == 0 else f"_{k + 1}"
        for i, (r, s) in enumerate(zip(res, m["steps"])):
            n = i + 1
            where = f"{name} step {n}, N = {N}"
            pp = columns(os.path.join(tmp, name, f"pressure{sfx}_step{n}.csv"))[:, 1]
            qq = columns(os.path.join(tmp, name, f"traction{sfx}_step{n}.csv"))[:, 1]
            xl, xr = float(s["x_left"]), float(s["x_right"])
            zones = s["zones"]
            stick = [zn for zn in zones if zn["kind"] == "stick"]
            sl, sr = float(stick[0]["x_left"]), float(stick[0]["x_right"])
            x, length = r["x"], xr - xl
            # away from the features where p or q goes like a square root: the contact's ends, the stick zone's,
            # and the ends of the memory's widths (centred punches: +-w/2); 4% of the contact length
            away = (x > xl + 0.04 * length) & (x < xr - 0.04 * length)
            smooth = away.copy()
            for xf in [sl, sr] + [sg * float(w) / 2 for w in s["memory"]["widths"] for sg in (-1, 1)]:
                smooth &= np.abs(x - xf) > 0.04 * length
            scale = f * pp.max()
            dq = np.abs(r["q"] - qq) / scale
            l1 = dq.sum() * h / length
            dp = (np.abs(r["p"] - pp) / pp.max())[away].max()
            ce = max(abs(r["contact"][0] - xl), abs(r["contact"][1] - xr)) / h
            se = max(abs(r["stick"][0] - sl), abs(r["stick"][1] - sr)) / h
            l1s.setdefault(n, []).append(l1)
            if verbose:
                print(f"{where}: q L1 {l1:.2e}, q away {dq[smooth].max():.2e}, edges {dq[away].max():.2e} "
                      f"({dq[away].max() / math.sqrt(h / length):.3f} sqrt(h/L)), p away {dp:.2e}, "
                      f"contact ends {ce:.2f} h, stick ends {se:.2f} h, increments {r['increments']}")
            check(f"{where}: P and Q as the BEM's", abs(float(s["P"]) - r["P"]) <= 1e-12 * r["P"]
                  and abs(float(s["Q"]) - r["Q"]) <= 1e-12 * r["P"], (s["P"], s["Q"], r["P"], r["Q"]))
            check(f"{where}: the traction's L1 error below {L1_BOUND[pname][k]:g} of f max p", l1 < L1_BOUND[pname][k],
                  l1)
            check(f"{where}: the traction away from the contact's ends within {EDGES_BOUND} sqrt(h/length) of f max p",
                  dq[away].max() < EDGES_BOUND * math.sqrt(h / length), dq[away].max())
            check(f"{where}: the traction away from the sqrt features within {AWAY_BOUND[pname][k]:g} of f max p",
                  dq[smooth].max() < AWAY_BOUND[pname][k], dq[smooth].max())
            check(f"{where}: the pressure away from the edges within {P_BOUND[pname][k]:g} of max p",
                  dp < P_BOUND[pname][k], dp)
            check(f"{where}: the contact's ends within {ENDS_BOUND} h", ce < ENDS_BOUND,
                  (r["contact"], xl, xr))
            check(f"{where}: the stick zone's ends within {ENDS_BOUND} h", se < ENDS_BOUND,
                  (r["stick"], sl, sr))
            # each slip zone's direction is the sign of the BEM's slip there (an element in from its ends), where
            # the zone is wider than 3 elements
            for zn in zones:
                if zn["kind"] == "slip" and float(zn["x_right"]) - float(zn["x_left"]) > 3 * h:
                    inside = (x > float(zn["x_left"]) + h) & (x < float(zn["x_right"]) - h) & r["in_contact"]
                    check(f"{where}: the slip zone {zn['x_left']}..{zn['x_right']} slips {zn['direction']}",
                          inside.any() and (r["sign"][inside] == zn["direction"]).all()
                          and not r["stick_mask"][inside].any(), r["sign"][inside])
            if r["Q"] == 0 and not s["memory"]["widths"]:
                check(f"{where}: no traction", np.abs(qq).max() == 0 and np.abs(r["q"]).max() < 1e-12 * scale)
    return l1s


for pname, hname, steps, a1 in cases:
    name = f"{pname}_{hname}"
    rc, out, err = runs[name].result()
    check(f"{name}: the scene runs", rc == 0 and "warning" not in err, err)
    if rc != 0:
        continue
    m = json.load(open(os.path.join(tmp, name, "manifest.json")))
    l1s = compare(name, pname, steps, bem[pname, hname], m)
    for n, errs in l1s.items():
        if n == 1:
            continue  # no traction: nothing converges
        rate = math.log(errs[0] / errs[-1]) / math.log(MESHES[-1] / MESHES[0])
        if verbose:
            print(f"{name} step {n}: L1 rate {rate:.2f}")
        check(f"{name} step {n}: the traction's L1 error falls at least as h^{RATE_MIN[pname]}",
              rate > RATE_MIN[pname], (rate, errs))
    # the Q-delta loop (history.csv) at constant P, where Dundurs' beta (which the BEM leaves out) moves delta by
    # the same amount at every step: delta - delta(step 1) against the BEM's, relative to the loop's amplitude
    if hname == "fretting":
        rows = [r.strip().split(",") for r in open(os.path.join(tmp, name, "history.csv"))]
        d = np.array([float(r[rows[0].index("delta")]) for r in rows[1:]])
        errs = []
        for N in MESHES:
            db = np.array([r["delta"] for r in bem[pname, hname][N]])
            errs.append(np.abs((d - d[0]) - (db - db[0])).max() / abs(d[1] - d[0]))
        if verbose:
            print(f"{name}: delta's errors {np.array(errs)}")
        check(f"{name}: the Q-delta loop as the BEM's to {DELTA_BOUND[pname]:g} at N = {MESHES[-1]} and falling",
              errs[-1] < DELTA_BOUND[pname] and errs[-1] < errs[0] / 2, errs)

# the exact back end: the BEM's bounds again, and the compiled outputs to 1e-11 of each field's scale
name = "hertz_below_f_exact"
rc, out, err = runs[name].result()
check(f"{name}: the scene runs", rc == 0 and "warning" not in err, err)
if rc == 0:
    m = json.load(open(os.path.join(tmp, name, "manifest.json")))
    compare(name, "hertz", exact_steps, bem["hertz", "below_f"], m)
    # not within 1e-9 a of the ends of the contacts (a0 and a1): a mesh's centre falls on -a0/2 to an ulp, where
    # p ~ sqrt(d) is conditioned by the edge's position (accuracy.md: "down to 1e-11 a"; compiled 0, exact 6e-7)
    worst = (0.0, "")
    ends = np.array([sg * w / 2 for w in (5.0, 8.0) for sg in (-1, 1)])
    for fname in sorted(os.listdir(os.path.join(tmp, name))):
        if fname.endswith(".csv") and fname != "history.csv":
            ex, co = (columns(os.path.join(tmp, d, fname)) for d in (name, "hertz_below_f"))
            keep = np.abs(ex[:, :1] - ends[None, :]).min(axis=1) > 1e-9 * 8.0
            d = np.abs(ex[keep, 1] - co[keep, 1]).max() / max(np.abs(ex[:, 1]).max(), 1e-300)
            worst = max(worst, (d, fname))
    check("hertz below_f: compiled = exact to 1e-11 of each output's scale", worst[0] < 1e-11, worst)
pool.shutdown()
print(f"{time.time() - t_start:.1f} s")
sys.exit(report())
