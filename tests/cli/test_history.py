#!/usr/bin/env python3
"""Load histories of [[step]] entries (theory.md §12): unloading, fretting cycles, normal loads under a
tangential one, against references computed without the history solver.

Run by meson: test_history.py PUNCHLINE_EXE SOURCE_DIR. References: the Hertz cylinder's tractions in
closed form (Mindlin and Deresiewicz), and for the paper's punch the memory's combination of normal
pressures, p(a) and p(c) from `punchline eval --field pressure`, at the widths where `eval --field
force` gives the forces the rules ask for.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402
from fretting_reference import hertz_cycle_energy, loop_area  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
tmp = tempfile.mkdtemp(prefix="punchline-history-test-")


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=900, cwd=tmp)
    return p.returncode, p.stdout, p.stderr


def columns(path):
    rows = [line.strip().split(",") for line in open(path) if line[:1] in "-0123456789"]
    return [[float(v) for v in r] for r in rows]


def write(name, text):
    with open(os.path.join(tmp, name), "w") as f:
        f.write(text)
    return name


MATERIAL = """[material]
E = 1000
nu = 0.4999
rigid_punch = true
plane = "strain"
friction = 0.5
"""
f = 0.5
A = 2 * (1 - 0.4999 ** 2) / 1000


def scene(profile, steps, outputs, backend="", xref=None):
    head = f'profile = "{profile}"\n' + (f'backend = "{backend}"\n' if backend else "")
    head += f"[history]\nxref = {xref!r}\n" if xref is not None else ""
    body = "".join("[[step]]\n" + "".join(f"{k} = {v}\n" for k, v in s.items()) for s in steps)
    return head + MATERIAL + body + outputs


def manifest(folder):
    return json.load(open(os.path.join(tmp, folder, "manifest.json")))


# --- the Hertz cylinder: Mindlin and Deresiewicz in closed form --------------------------------------
R = 40.0
write("hertz.prof", f"let A = {A!r}\nparam R = {R}\nframe x0 = -a/2\nedges smooth smooth\n"
                    "gap = sympower(2, 1/(2*R))\n")


def hertz_p(s, x):  # p(s, x) = sqrt(s^2/4 - x^2)/(A R): P(s) = pi s^2 / (8 A R)
    return math.sqrt(max(s * s / 4 - x * x, 0.0)) / (A * R)


def hertz_P(s):
    return math.pi * s * s / (8 * A * R)


def hertz_width(P):
    return math.sqrt(8 * A * R * P / math.pi)


a = 4.0
P = hertz_P(a)
Q1 = 0.7 * f * P
history = [{"contact": a}, {"tangential": Q1}, {"tangential": 0.2 * f * P}, {"tangential": -Q1},
           {"tangential": Q1}, {"tangential": -0.3 * f * P}]
xs = "line = [-2.2, 2.2, 89]"
outputs = "".join(f'[[output]]\nfield = "{fld}"\nsteps = [2, 3, 4, 5, 6]\n{xs}\n' for fld in ("traction",))
for backend, bound in (("exact", 1e-12), ("", 1e-11)):
    folder = "hertz_" + (backend or "compiled")
    name = write(folder + ".scene", scene("hertz.prof", history, outputs, backend))
    rc, out, err = run("run", name, "-o", folder)
    check(f"a fretting history of the Hertz cylinder runs ({backend or 'compiled'})", rc == 0, err)
    if rc != 0:
        continue
    m = manifest(folder)
    # the reference: q after each step from the turning points, Mindlin and Deresiewicz
    # loading to Q1: c1 = a sqrt(1 - Q1/(f P)); unloading by dQ from a turning point Qt: the widths above
    # c = width(P - |Qt - Q|/(2f)) change by 2f in the direction of the change
    c1 = hertz_width(P - Q1 / f)
    turning = {2: [(c1, 1)],
               3: [(c1, 1), (hertz_width(P - (Q1 - 0.2 * f * P) / (2 * f)), -2)],
               4: [(c1, 1), (hertz_width(P - (2 * Q1) / (2 * f)), -2)],  # the turning point at c1 erased
               5: [(c1, 1)],
               6: [(c1, 1), (hertz_width(P - (Q1 + 0.3 * f * P) / (2 * f)), -2)]}
    scale = f * hertz_p(a, 0)
    for n, terms in turning.items():
        rows = columns(os.path.join(tmp, folder, f"traction_step{n}.csv"))
        err_max = 0.0
        for x, q in rows:
            ref = sum(k * f * (hertz_p(a, x) - hertz_p(c, x)) for c, k in terms)
            err_max = max(err_max, abs(q - ref) / scale)
        check(f"{folder} step {n}: traction = Mindlin-Deresiewicz to {bound:g} of f p0", err_max < bound,
              f"{err_max:.3g}")
        # Coulomb: |q| <= f p everywhere; q = -f p in the reverse slip zone of an unloading
        check(f"{folder} step {n}: |q| <= f p",
              all(abs(q) <= f * hertz_p(a, x) * (1 + 1e-9) + 1e-9 * scale for x, q in rows))
    zones = m["steps"][2]["zones"]
    check(f"{folder}: the unloading's zones are reverse slip, stick, reverse slip",
          [z["kind"] for z in zones] == ["slip", "stick", "slip"] and zones[0]["direction"] == -1, zones)
    c2 = hertz_width(P - (Q1 - 0.2 * f * P) / (2 * f))
    check(f"{folder}: the stick zone ends at c2/2", abs(float(zones[1]["x_right"]) - c2 / 2) < 1e-12 * a,
          zones[1])
    check(f"{folder}: Q of step 3 as given", abs(float(m["steps"][2]["Q"]) - 0.2 * f * P) < 1e-12 * P)
    # history.csv: the punch's displacement delta (the Q-delta loop). The memory is linear in it: the
    # cycle closes (step 5 = step 2), -Q1 mirrors +Q1 about the unloaded state, and unloading follows
    # Masing's rule, delta(Q) - delta(0) = (delta(Q1) - delta(0)) - 2 delta_load((Q1 - Q)/2), with
    # delta_load from a loading alone to (Q1 - Q)/2
    h = [line.strip().split(",") for line in open(os.path.join(tmp, folder, "history.csv"))][1:]
    delta = {int(r[0]): float(r[9]) for r in h}
    scale = abs(delta[2] - delta[1])
    check(f"{folder}: history.csv, a row per step", m["history"]["file"] == "history.csv" and len(h) == 6,
          m.get("history"))
    check(f"{folder}: the loop closes", abs(delta[5] - delta[2]) < 1e-12 * scale, (delta[5], delta[2]))
    check(f"{folder}: -Q1 mirrors +Q1", abs(delta[2] + delta[4] - 2 * delta[1]) < 1e-12 * scale,
          (delta[1], delta[2], delta[4]))
    check(f"{folder}: delta follows Q", delta[3] < delta[2] and delta[2] > delta[1] and delta[4] < delta[1],
          delta)
    # the energy of the closed cycle Q1 -> 0.2 f P -> -Q1 -> Q1 (steps 2 to 5): the integral of traction
    # times slip in closed form (tests/support/fretting_reference.py), free of the datum
    W = hertz_cycle_energy(A, R, a / 2, f, Q1)
    cyc = m["steps"][4].get("cycle", {})
    check(f"{folder}: step 5 closes the cycle from step 2; its energy = int q ds to 1e-12",
          cyc.get("from_step") == 2 and abs(float(cyc["energy"]) - W) < 1e-12 * W, (cyc, W))
    check(f"{folder}: history.csv's cycle_from and energy, on the closing step only",
          h[4][10] == "2" and float(h[4][11]) == float(cyc["energy"]) and all(r[10] == "" for r in h[:4]),
          [r[10:] for r in h])
    load = write(folder + "_load.scene",
                 scene("hertz.prof", [{"contact": a}, {"tangential": (Q1 - 0.2 * f * P) / 2}], "", backend))
    rc, out, err = run("run", load, "-o", folder + "_load")
    hl = [line.strip().split(",") for line in open(os.path.join(tmp, folder + "_load", "history.csv"))][1:]
    dl = float(hl[1][9]) - float(hl[0][9])
    check(f"{folder}: unloading follows Masing's rule",
          abs((delta[3] - delta[1]) - ((delta[2] - delta[1]) - 2 * dl)) < 1e-11 * scale,
          (delta[3] - delta[1], delta[2] - delta[1], dl))

# --- the energy as the loop's area: int Q d(delta) over the cycle in n parts (trapezoids, Richardson's
# extrapolation of n and 2n), the datum far away ([history] xref: its part of delta is a multiple of Q
# as the datum recedes, and adds nothing over a closed loop) --------------------------------------------
def cycle_by_area(profile, contact, Q1, n, backend=""):
    down = [{"tangential": Q1 - 2 * Q1 * i / n} for i in range(1, n + 1)]
    up = [{"tangential": -Q1 + 2 * Q1 * i / n} for i in range(1, n + 1)]
    name = write(f"area_{n}.scene", scene(profile, [{"contact": contact}, {"tangential": Q1}] + down + up, "",
                                          backend, xref=1e7))
    rc, out, err = run("run", name, "-o", f"area_{n}", "--force")
    check(f"a cycle in {n} parts a branch runs", rc == 0, err)
    rows = [line.strip().split(",") for line in open(os.path.join(tmp, f"area_{n}", "history.csv"))][2:]
    return loop_area([float(r[3]) for r in rows], [float(r[9]) for r in rows]), float(rows[-1][11])


for profile, contact, Q1c in (("hertz.prof", a, Q1), ("flat_rounded.prof", 12.4, 20.0)):
    if profile == "flat_rounded.prof":
        write("flat_rounded.prof", open(os.path.join(src, "profiles", "flat_rounded.prof")).read())
    (coarse, W), (fine, W2) = cycle_by_area(profile, contact, Q1c, 8), cycle_by_area(profile, contact, Q1c, 16)
    area = fine + (fine - coarse) / 3
    # measured: the trapezoids' error falls by 4 with each halving; Richardson's leaves about 1e-6
    check(f"{profile}: the cycle's energy = the Q-delta loop's area",
          W == W2 and abs(area - W) < 2e-5 * W and abs(area - W) < abs(fine - W) / 10, (W, area, fine))

# --- the paper's punch: the issue's unloading, against pressures at the memory's widths ---------------
shutil_prof = os.path.join(src, "profiles", "flat_rounded.prof")
write("flat_rounded.prof", open(shutil_prof).read())
steps = [{"contact": 12.4}, {"tangential": 20}, {"tangential": 10}, {"tangential": 5}, {"contact": 11.6},
         {"force": 40, "tangential": 12}]
out_lines = "".join(f'[[output]]\nfield = "{fld}"\nsteps = [1, 2, 3, 4, 5, 6]\nline = [-7, 7, 57]\n'
                    for fld in ("pressure", "traction"))
out_lines += '[[output]]\nfield = "ux"\nsteps = [3, 5, 6]\nline = [-20, 20, 41]\nxref = 20\n'
out_lines += '[[output]]\nfield = "uz"\nsteps = [3, 6]\nline = [-20, 20, 41]\nxref = 20\n'
out_lines += '[[output]]\nfield = "stress"\nsteps = [3, 6]\ngrid = { x = [-8, 8, 9], z = [-6, -0.5, 4] }\n'
results = {}
for backend in ("exact", ""):
    folder = "paper_" + (backend or "compiled")
    name = write(folder + ".scene", scene("flat_rounded.prof", steps, out_lines, backend))
    rc, out, err = run("run", name, "-o", folder)
    check(f"the paper's punch: load, unload, recede, load again ({backend or 'compiled'})", rc == 0, err)
    results[folder] = rc == 0
if all(results.values()):
    m = manifest("paper_exact")
    # the independent reference of step 3: q = f (p(a) - p(c1)) - 2 f (p(a) - p(c2)), where
    # P(a) - P(c1) = Q1/f and P(a) - P(c2) = (Q1 - Q)/(2 f): the widths from the manifest's memory,
    # their forces and pressures from eval
    mem = m["steps"][2]["memory"]
    widths = [float(w) for w in mem["widths"]]
    coeffs = [float(g) for g in mem["coefficients"]]
    check("step 3's memory: +f on (c1, c2], -f on (c2, a]",
          len(widths) == 3 and coeffs == [0.5, -0.5] and widths[2] == 12.4, mem)
    rc, out, err = run("eval", "flat_rounded.prof", "--field", "force", "--backend", "exact",
                       f"--at={widths[0]!r},{widths[1]!r},12.4")
    Pc1, Pc2, Pa = [float(r.split(",")[1]) for r in out.strip().splitlines()[1:]]
    check("P(a) - P(c1) = Q1/f", abs((Pa - Pc1) - 20 / f) < 1e-12 * Pa, (Pa - Pc1))
    check("P(a) - P(c2) = (Q1 - Q)/(2f)", abs((Pa - Pc2) - (20 - 10) / (2 * f)) < 1e-12 * Pa, (Pa - Pc2))
    xs = [r[0] for r in columns(os.path.join(tmp, "paper_exact", "traction_step3.csv"))]
    at = "--at=" + ",".join(repr(x) for x in xs)
    p = {}
    for w in (widths[0], widths[1], 12.4):
        rc, out, err = run("eval", "flat_rounded.prof", "--set", f"a={w!r}", "--field", "pressure",
                           "--backend", "exact", at)
        p[w] = [float(r.split(",")[1]) for r in out.strip().splitlines()[1:]]
    pa, p1, p2 = p[12.4], p[widths[0]], p[widths[1]]
    scale = max(pa)
    for folder, bound in (("paper_exact", 1e-12), ("paper_compiled", 1e-11)):
        rows = columns(os.path.join(tmp, folder, "traction_step3.csv"))
        err_max = max(abs(q - (f * (pa[i] - p1[i]) - 2 * f * (pa[i] - p2[i]))) / (f * scale)
                      for i, (x, q) in enumerate(rows))
        check(f"{folder}: the unloading's traction, the reference to {bound:g}", err_max < bound, err_max)
        q6 = {round(x, 9): q for x, q in rows}
        check(f"{folder}: at x = +-6 the unloading's traction is negative", q6[6.0] < 0 and q6[-6.0] < 0,
              (q6[6.0], q6[-6.0]))
    # every field at every step: compiled against exact, 1e-11 of each output's scale
    worst = (0.0, "")
    for fname in sorted(os.listdir(os.path.join(tmp, "paper_exact"))):
        if not fname.endswith(".csv") or fname == "history.csv":
            continue
        E = columns(os.path.join(tmp, "paper_exact", fname))
        C = columns(os.path.join(tmp, "paper_compiled", fname))
        for c in range(1, len(E[0])):
            sc = max(abs(r[c]) for r in E) or 1
            d = max(abs(e[c] - k[c]) for e, k in zip(E, C)) / sc
            worst = max(worst, (d, f"{fname} column {c}"))
    check("every field of the history: compiled = exact to 1e-11", worst[0] < 1e-11, worst)
    # eval --memory: a step's memory as the manifest prints it (17 digits: the doubles themselves)
    # gives that step's fields at any points, on both backends
    memory = "--memory=" + ",".join(f"{w}:{g}" for w, g in zip(mem["widths"], mem["coefficients"])) + \
        "," + mem["widths"][-1]
    for backend, folder, bound in (("exact", "paper_exact", 1e-12), ("compiled", "paper_compiled", 1e-11)):
        for fld, fname, points in (("traction", "traction_step3.csv", at),
                                   ("stress", "stress_step3.csv", None)):
            rows = columns(os.path.join(tmp, folder, fname))
            pts = points or "--at=" + ",".join(f"{r[0]!r}:{r[1]!r}" for r in rows)
            rc, out, err = run("eval", "flat_rounded.prof", "--set", "a=12.4", "--field", fld, memory,
                               "--backend", backend, pts)
            got = [[float(v) for v in r.split(",")] for r in out.strip().splitlines()[1:]] if rc == 0 else []
            sc = max(abs(v) for r in rows for v in r[2 if fld == "stress" else 1:])
            d = max((abs(u - v) for g, r in zip(got, rows) for u, v in zip(g, r)), default=1.0) / sc
            check(f"eval --memory ({backend}) = run's step 3 {fld} to {bound:g}",
                  rc == 0 and len(got) == len(rows) and d < bound, (d, err))
    for bad, says in (("--memory=12.4", "at least one piece"), ("--memory=11:0.5,10:0.1,12.4", "must increase"),
                      ("--memory=11:0.5,13", "within [0, a]"), ("--memory=11:x,12.4", "'x' is not a number")):
        rc, out, err = run("eval", "flat_rounded.prof", "--set", "a=12.4", "--field", "traction", bad, "--at=0")
        check(f"eval {bad}: a usage error that says why", rc == 2 and says in err and out == "", err)
    # eval SCENE --step K: the step's fields as run computes them, its forces and zones on standard error
    for backend, folder, bound in (("exact", "paper_exact", 1e-12), ("compiled", "paper_compiled", 1e-11)):
        rows = columns(os.path.join(tmp, folder, "traction_step3.csv"))
        rc, out, err = run("eval", folder + ".scene", "--step", "3", "--field", "traction", "--backend", backend, at)
        got = [[float(v) for v in r.split(",")] for r in out.strip().splitlines()[1:]] if rc == 0 else []
        d = max((abs(g[1] - r[1]) for g, r in zip(got, rows)), default=1.0) / max(abs(r[1]) for r in rows)
        check(f"eval --step 3 ({backend}) = run's step 3 traction to {bound:g}", rc == 0 and len(got) == len(rows)
              and d < bound, (d, err))
        z = m["steps"][2]["zones"]
        said = re.findall(r"(stick|slip) \[([-0-9.e]+), ([-0-9.e]+)\]( \([+-]\))?", err)
        check(f"eval --step 3 ({backend}): standard error gives Q and the manifest's zones (6 digits)",
              "Q = 10;" in err and len(said) == len(z) and
              all(k == r["kind"] and abs(float(lo) - float(r["x_left"])) < 1e-5 * 12.4 and
                  abs(float(hi) - float(r["x_right"])) < 1e-5 * 12.4 and
                  d == ("" if "direction" not in r else " (+)" if r["direction"] > 0 else " (-)")
                  for (k, lo, hi, d), r in zip(said, z)), (err, z))
    for file, args, says in (("paper_exact.scene", ["--step", "7"], "has 6 steps"),
                             ("paper_exact.scene", ["--step", "0"], "a step number from 1"),
                             ("paper_exact.scene", ["--step", "2", "--set", "a=12"], "the step's"),
                             ("paper_exact.scene", ["--step", "2", memory], "not both"),
                             ("flat_rounded.prof", ["--step", "2"], "is a profile")):
        rc, out, err = run("eval", file, *args, "--field", "traction", "--at=0")
        check(f"eval {file} {' '.join(args)}: a usage error", rc == 2 and says in err and out == "", err)
    rc, out, err = run("eval", "flat_rounded.prof", "--set", "a=12.4", "--set", "f=0.5", "--field", "traction",
                       memory, "--at=0")
    check("eval --memory with f: refused (the memory or astar and f)", rc == 2 and "not both" in err, err)
    # the receding step: Q unchanged, P falls; the stick zone shrinks, the memory keeps Q
    s5 = m["steps"][4]
    check("step 5: the contact recedes at Q = 5", abs(float(s5["Q"]) - 5) < 1e-12 and float(s5["a"]) == 11.6,
          s5)
    s6 = m["steps"][5]
    check("step 6: P = 40, Q = 12", abs(float(s6["P"]) - 40) < 1e-12 * 40 and abs(float(s6["Q"]) - 12) < 1e-12,
          s6)

# --- the loop plot: each step's path traced on the kernels, its ends history.csv's --------------------
rc, out, err = run("run", os.path.join(src, "profiles", "fretting_cycle.scene"), "-o", "fretting")
check("fretting_cycle.scene runs", rc == 0, err)
if rc == 0:
    lp = [r.split(",") for r in open(os.path.join(tmp, "fretting", "loop.csv")).read().splitlines()]
    hist = [r.split(",") for r in open(os.path.join(tmp, "fretting", "history.csv")).read().splitlines()[1:]]
    check("loop.csv: delta,Q,delta_slip, 16 states for each step after the first", lp[0] == ["delta", "Q", "delta_slip"]
          and len(lp) == 1 + 1 + 16 * 4, (lp[0], len(lp)))
    ends = [lp[1]] + [lp[1 + 16 * k] for k in range(1, 5)]
    dscale = max(abs(float(r[9])) for r in hist)
    check("loop.csv: its steps' ends are history.csv's delta and Q (1e-11)",
          all(abs(float(e[0]) - float(h[9])) < 1e-11 * dscale and abs(float(e[1]) - float(h[3])) < 1e-12 * 20
              for e, h in zip(ends, hist)), (ends, [h[9] for h in hist]))
    d, q, ds = ([float(r[k]) for r in lp[1:]] for k in range(3))
    # at constant contact the elastic part C(a) Q adds no area: the trapezoids telescope
    check("loop: delta_slip encloses the area delta does", abs(loop_area(q[16:], d[16:]) - loop_area(q[16:], ds[16:]))
          < 1e-9 * abs(loop_area(q[16:], d[16:])), (loop_area(q[16:], d[16:]), loop_area(q[16:], ds[16:])))
    fig = [f for f in manifest("fretting")["figures"] if f["name"] == "loop"]
    check("the manifest records the loop figure", len(fig) == 1 and fig[0]["kind"] == "loop" and
          fig[0]["data"] == ["loop.csv"], fig)
for text, says, why in (('[[plot]]\nkind = "loop"\nfield = "traction"\n', "'field'", "a loop with an output's key"),
                        ('[[plot]]\nkind = "loops"\n', "must be \"loop\"", "an unknown kind")):
    rc, out, err = run("run", write("badloop.scene", scene("flat_rounded.prof", [{"contact": 12.4}], text)), "-o", "bl")
    check(f"[[plot]]: {why} is refused with its place", rc == 3 and says in err and "badloop.scene:" in err, err)
rc, out, err = run("run", write("oldloop.scene", 'profile = "flat_rounded.prof"\n' + MATERIAL +
                                "[[normal]]\ncontact = 12\n[[plot]]\nkind = \"loop\"\n"), "-o", "ol")
check("[[plot]] loop: refused without a [[step]] history", rc == 3 and "[[step]]" in err, err)

# --- the old form: a falling [[tangential]] force after a rising one unloads from the rising one's Q ------
old = 'profile = "flat_rounded.prof"\n' + MATERIAL + "[[normal]]\ncontact = 12.4\n[[tangential]]\nforce = 20\n" \
      "[[tangential]]\nforce = 10\n" + '[[output]]\nfield = "traction"\nsteps = [3]\nline = [-7, 7, 29]\n'
new = scene("flat_rounded.prof", [{"contact": 12.4}, {"tangential": 20}, {"tangential": 10}],
            '[[output]]\nfield = "traction"\nsteps = [3]\nline = [-7, 7, 29]\n')
for label, text in (("old", old), ("new", new)):
    rc, out, err = run("run", write(f"form_{label}.scene", text), "-o", f"form_{label}")
    check(f"rising then falling Q, the {label} form, runs", rc == 0, err)
if all(os.path.exists(os.path.join(tmp, f"form_{k}", "traction_step3.csv")) for k in ("old", "new")):
    qo, qn = (columns(os.path.join(tmp, f"form_{k}", "traction_step3.csv")) for k in ("old", "new"))
    d = max(abs(u[1] - v[1]) for u, v in zip(qo, qn))
    check("[[tangential]] 20 then 10 = [[step]] 20 then 10 (the unloading, not a loading from 0)", d < 1e-12, d)

# --- errors: their place, their reason, exit 4 for a sliding punch ------------------------------------
name = write("mixed.scene", scene("flat_rounded.prof", [{"contact": 12}], "") + "[[normal]]\ncontact = 12\n")
rc, out, err = run("run", name, "-o", "mixed")
check("[[step]] beside [[normal]]: refused with its place", rc == 3 and "not both" in err and "mixed.scene:" in err,
      err)
name = write("slides.scene", scene("flat_rounded.prof", [{"contact": 12.4}, {"tangential": -30}], ""))
rc, out, err = run("run", name, "-o", "slides")
check("|Q| >= f P: refused naming the step (exit 4)", rc == 4 and "step 2" in err and "slides" in err, err)
check("a refused history writes nothing", not os.path.exists(os.path.join(tmp, "slides")))
name = write("recede.scene", scene("flat_rounded.prof", [{"contact": 12.4}, {"tangential": 20},
                                                         {"contact": 10.8}], ""))
rc, out, err = run("run", name, "-o", "recede")
check("a receding contact that cannot hold Q: refused at its step", rc == 4 and "step 3" in err, err)
name = write("empty.scene", scene("flat_rounded.prof", [{"contact": 12.4}], "") + "[[step]]\n")
rc, out, err = run("run", name, "-o", "empty")
check("an empty [[step]]: refused", rc == 3 and "sets 'contact' or 'force'" in err, err)
name = write("first.scene", scene("flat_rounded.prof", [{"tangential": 3}], ""))
rc, out, err = run("run", name, "-o", "first")
check("a first step without a normal load: refused", rc == 3 and "first [[step]] needs a normal load" in err, err)

# --- sweeps over a [[step]] history: the one solver in double precision against `run`'s exact one ------
cycle = [{"contact": 12.4}, {"tangential": 1}, {"tangential": -1}, {"tangential": 1}]
name = write("sw.scene", scene("flat_rounded.prof", cycle, ""))
rc, out, err = run("sweep", name, "--vary", "history.tangential_scale=5,15", "--vary", "step.1.contact=12,12.4",
                   "--report", "energy,stick,tforce,contact", "-o", "sw.csv")
check("sweep over a [[step]] history runs", rc == 0, err)
rows = [r.split(",") for r in open(os.path.join(tmp, "sw.csv")).read().splitlines()[1:]] if rc == 0 else []
check("sweep: a row per point, all admissible", len(rows) == 4 and all(r[-1] == "yes" for r in rows), rows)
for r in rows:
    scale, contact = float(r[0]), float(r[1])
    steps = [{"contact": contact}] + [{"tangential": scale * s["tangential"]} for s in cycle[1:]]
    folder = f"sw_run_{scale:g}_{contact:g}"
    rc, out, err = run("run", write(folder + ".scene", scene("flat_rounded.prof", steps, "")), "-o", folder)
    last = [line.strip().split(",") for line in open(os.path.join(tmp, folder, "history.csv"))][-1]
    W, stick = float(last[11]), float(last[7]) - float(last[6])
    check(f"sweep at Q1 = {scale:g}, a = {contact:g}: the cycle's energy = run's to 1e-11 (from step 2)",
          abs(float(r[2]) - W) < 1e-11 * W and r[3] == "2" and last[10] == "2", (r, W))
    check(f"sweep at Q1 = {scale:g}, a = {contact:g}: stick, Q and a = run's",
          abs(float(r[4]) - stick) < 1e-11 * contact and abs(float(r[5]) - scale) < 1e-12 * scale and
          float(r[6]) == contact, (r, stick))
# the largest von Mises stress at the cycle's extremes (steps 2 and 4: Q1, step 3: -Q1): max_von_mises of the
# history stopped at each extreme step, and at the place reported the stress that run computes there
rc, out, err = run("sweep", name, "--vary", "history.tangential_scale=15,20", "--report", "cycle_von_mises",
                   "-o", "swc.csv")
cyc = [[float(v) for v in r.split(",")[:-1]] for r in open(os.path.join(tmp, "swc.csv")).read().splitlines()[1:]] \
    if rc == 0 else []
check("sweep --report cycle_von_mises: a row per point, both extremes", len(cyc) == 2 and all(len(r) == 7 for r in cyc),
      (cyc, err))
for k, step in ((1, 2), (4, 3)):
    rc, out, err = run("sweep", name, "--vary", "history.tangential_scale=15,20", "--step", str(step), "--report",
                       "max_von_mises", "-o", f"swm{step}.csv")
    per = [[float(v) for v in r.split(",")[:-1]] for r in
           open(os.path.join(tmp, f"swm{step}.csv")).read().splitlines()[1:]] if rc == 0 else []
    check(f"cycle_von_mises at {'Q max' if k == 1 else 'Q min'} = max_von_mises of step {step}",
          len(per) == len(cyc) == 2 and all(c[k:k + 3] == p[1:4] for c, p in zip(cyc, per)), (cyc, per))
for r in cyc[:1]:
    steps = [{"contact": 12.4}] + [{"tangential": r[0] * s["tangential"]} for s in cycle[1:]]
    pts = [(r[2], r[3]), (r[5], r[6])]
    outs = "".join(f'[[output]]\nfield = "stress"\nsteps = [{n}]\n'
                   f'grid = {{ x = [{x!r}, {x!r}, 1], z = [{z!r}, {z!r}, 1] }}\n'
                   for n, (x, z) in ((2, pts[0]), (3, pts[1])))
    rc, out, err = run("run", write("swc_run.scene", scene("flat_rounded.prof", steps, outs)), "-o", "swc_run")
    vm = [columns(os.path.join(tmp, "swc_run", name))[0][5] if rc == 0 else 0
          for name in ("stress_step2.csv", "stress_2_step3.csv")]  # the second output of a field: stress_2
    check("cycle_von_mises: run's von Mises at the places reported (1e-11)",
          rc == 0 and abs(vm[0] - r[1]) < 1e-11 * r[1] and abs(vm[1] - r[4]) < 1e-11 * r[4], (vm, r, err))
    # (the optimiser's own precision, about 1e-6 a in position: the peak is at the surface by an edge, steep)
    check("cycle_von_mises: Q1 and -Q1 mirror the stresses (the same largest value)", abs(r[1] - r[4]) < 1e-7 * r[1]
          and abs(r[2] + r[5]) < 1e-5 * 12.4, r)
rc, out, err = run("sweep", os.path.join(src, "profiles", "jaeger2002_fem.scene"), "--vary", "friction=0.4,0.5",
                   "--report", "cycle_von_mises", "-o", "bad.csv")
check("sweep: cycle_von_mises of a [[normal]]/[[tangential]] history is refused", rc == 2 and "[[step]]" in err, err)
rc, out, err = run("sweep", name, "--vary", "step.2.tangential=3,4", "--step", "3", "--report", "energy,tforce",
                   "-o", "sw3.csv")
rows = [r for r in open(os.path.join(tmp, "sw3.csv")).read().splitlines()[1:]] if rc == 0 else []
check("sweep: a step that closes no cycle has no energy, and says so", rc == 0 and len(rows) == 2 and
      all("no cycle closes by step 3" in r for r in rows), (rows, err))
for args, says, why in ((["--vary", "step.7.tangential=1,2"], "has 4 [[step]] entries", "a step beyond the history"),
                        (["--vary", "step.2.tangentail=1,2"], "did you mean 'step.2.tangential'", "a misspelt entry"),
                        (["--vary", "step.4.tangential=1,2", "--step", "3"], "after the reported step 3",
                         "a step after the reported one")):
    rc, out, err = run("sweep", name, *args, "-o", "bad.csv")
    check(f"sweep: {why} is a usage error", rc == 2 and says in err, err)
fem = os.path.join(src, "profiles", "jaeger2002_fem.scene")
rc, out, err = run("sweep", fem, "--vary", "friction=0.4,0.5", "--report", "energy", "-o", "bad.csv")
check("sweep: the energy of a [[normal]]/[[tangential]] history is refused", rc == 2 and "[[step]]" in err, err)
rc, out, err = run("sweep", fem, "--vary", "step.1.contact=12,13", "-o", "bad.csv")
check("sweep: step.K of a [[normal]]/[[tangential]] history is refused", rc == 2 and "no [[step]]" in err, err)
# the older form in a sweep: the same solver as run's, so a falling [[tangential]] force unloads (not a
# loading from 0, whose stick zone would be shorter), and a sliding punch has the same message
rc, out, err = run("sweep", write("form_old_sweep.scene", old), "--vary", "friction=0.5,0.3", "--report",
                   "stick,tforce", "-o", "sw_old.csv")
rows = [r.split(",") for r in open(os.path.join(tmp, "sw_old.csv")).read().splitlines()[1:]] if rc == 0 else []
s3 = manifest("form_old")["steps"][2] if os.path.exists(os.path.join(tmp, "form_old", "manifest.json")) else {}
check("sweep of the older form: a falling Q's stick zone and Q are run's (1e-11)", len(rows) == 2 and "astar" in s3
      and abs(float(rows[0][1]) - float(s3["astar"])) < 1e-11 * 12.4 and abs(float(rows[0][2]) - 10) < 1e-11 * 10,
      (rows, s3))
check("sweep of the older form: Q = 20 at f = 0.3 slides, said as run says it", len(rows) == 2 and
      "reaches f P" in ",".join(rows[1]) and "(friction 0.3)" in ",".join(rows[1]), rows)

sys.exit(report())
