#!/usr/bin/env python3
"""Load histories of the paper's punch (flat_rounded.prof: c = 10, R = 80, E = 1000, nu = 0.4999, plane strain,
rigid punch, f = 0.5) through [[step]] scenes on 30 digits, against a reference that never runs punchline
(tests/support/paper_punch_reference.py: the pressure and force by quadrature of Muskhelishvili's direct
forms in mpmath at 50 digits). Each step's traction is the memory's sum of f (p(a) - p(c)) terms (theory.md
§6, §12), the widths c found from the forces the Mindlin-Deresiewicz and Masing rules ask for:
  fretting  a full cycle 0 -> Q1 -> 0.2 Q1 -> -Q1 -> -0.4 Q1 -> Q1 -> Q2 = 1.2 Q1 at a = 12.4, Q1 = 20
  below_f   a straight step from the unloaded state to (P(12.4), 0.3 P(12.4)); and the same end after a
            preload to a0 = 10.5
  normal_up a = 11, Q0 = 5, then a = 12.4 at constant Q
  above_f   a = 11, then a straight step to (P(12.4), 21), dQ/dP > f
Each on the exact backend (digits = 30) and the compiled one (the default, no digits; the history itself is
then solved on the exact backend at 17 digits): the traction on 31 points of the line -6.1 < x < 6.1 at every
step, within 1e-12 (exact) and 1e-11 (compiled) of f max p(a) on the line; the manifest's a and P against the
reference's, its Q against the prescribed Q, its memory (widths and coefficients, and the force they carry by
the reference's P), its zones, and history.csv's row of each step, to 1e-25 (exact) and 1e-14 (compiled) of
their scales (a, P, f P, f).

Q2 is 1.2 Q1, not more: 1.3 Q1 = 26 exceeds f P(12.4) = 24.95 (the punch slides, and punchline refuses the
step; test_history.py checks the refusal). Likewise Q0 = 5 < f P(11) = 6.42.

Measured (largest over the steps; exact backend, compiled):
  traction / (f max p)    fretting 1.2e-30, 1.0e-14; below_f 1.2e-30, 6.0e-15; below_f_preload 1.3e-30, 6.5e-15;
                          normal_up 5.5e-31, 3.7e-15; above_f 1.2e-30, 1.0e-14
  P, Q, widths, zones     within 4.1e-30 and 3.8e-17 (Q exactly as given: the manifest prints it)
  the memory's force      4.1e-29 (fretting, normal_up) and 1.7e-16 of f P: the printed widths' rounding
                          times P'(w)
The exact scenes take 0.4 s (below_f) to 7 s (fretting), the compiled ones 1 to 2.5 s, the reference 8 s (4 s
of them its self-test): about 30 s in all on an idle machine (45 s on a busy one).

Run by meson: test_history_exact.py PUNCHLINE_EXE SOURCE_DIR (mpmath: meson's py_numeric interpreter).
"""
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import namedtuple

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402
from mpmath import mpf  # noqa: E402
from paper_punch_reference import paper_punch, self_test  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
tmp = tempfile.mkdtemp(prefix="punchline-history-exact-test-")
t_start = time.time()


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=900, cwd=tmp)
    return p.returncode, p.stdout, p.stderr


with open(os.path.join(src, "profiles", "flat_rounded.prof")) as fin, open(os.path.join(tmp, "flat_rounded.prof"),
                                                                           "w") as fout:
    fout.write(fin.read())

MATERIAL = """[material]
E = 1000
nu = 0.4999
rigid_punch = true
plane = "strain"
friction = 0.5
"""
# the displacement datum at the centre, in every step's stick zone: history.csv's delta is then 0 and costs
# nothing; a datum outside the contact costs about 7 s a step at 30 digits (the far field's series), and
# delta is test_history.py's to check, not this test's
HEAD = '[history]\nxref = 0\n'
LINE = ("-6.1", "6.1", 31)  # the scene's line = [-6.1, 6.1, 31]: punchline's points are exact rationals


def scene(steps, backend):
    # exact: 30 digits on the exact backend; compiled: no digits (digits > 17 would take the exact one)
    head = 'profile = "flat_rounded.prof"\n' + ('digits = 30\nbackend = "exact"\n' if backend == "exact" else "")
    body = "".join("[[step]]\n" + "".join(f"{k} = {v}\n" for k, v in s.load.items()) for s in steps)
    out = (f'[[output]]\nfield = "traction"\nsteps = {list(range(1, len(steps) + 1))}\n'
           f"line = [{LINE[0]}, {LINE[1]}, {LINE[2]}]\n")
    return head + HEAD + MATERIAL + body + out


# --- the reference (paper_punch_reference.py only) ----------------------------------------------------------
# its own checks first: Hertz's pressure and force (the sign and normalisation of the direct forms),
# Ciavarella's closed form of P, the root finder (4 s)
check("the reference's self-test", self_test())
pp = paper_punch()
f = mpf("0.5")
_p = {}


def p(w, x):  # the normal pressure of contact w at x (0 outside it), each once
    if (w, x) not in _p:
        _p[w, x] = pp.pressure(w, x) if w > 0 else mpf(0)
    return _p[w, x]


def below(upper, depth):
    """The width c with P(upper) - P(c) = depth (a flat punch's force of the memory)."""
    return pp.width(pp.force(upper) - depth)


def given(v):
    """A load as the scene says it (TOML floats: punchline reads the double's shortest decimal) and as the
    reference takes it, that decimal exactly."""
    text = repr(float(v))
    return text, mpf(text)


# A step: its [[step]] keys, the contact a, the tangential force Q (prescribed, exact), the memory's traction as
# terms (g, upper, lower): q = sum g (p(upper) - p(lower)), and the stick zone (its width, the slip's direction,
# 0 when the step ended sticking: the whole contact)
Step = namedtuple("Step", "load a Q terms stick")
a1, a0 = mpf("12.4"), mpf("11")
P1 = pp.force(a1)
histories = {}

# (a) fretting at constant P (Mindlin-Deresiewicz, Masing). Loading to Q1 slips the widths above c1; each reversal
# adds 2 f (p(a) - p(c)) of its sign with P(a) - P(c) = |change since the turning point| / (2 f); a branch that
# reaches the mirrored first loading (|Q - Qt| = 2 Q1) erases its turning point: the state is the first loading's
# (of the opposite sign) again, a factor 1.
Q1 = mpf(20)
c1 = below(a1, Q1 / f)
c2 = below(a1, (Q1 - 4) / (2 * f))
c3 = below(a1, (Q1 - (-Q1)) / (2 * f))  # = c1: -f (p(a) - p(c1)), the turning point at Q1 erased
c4 = below(a1, (-8 - (-Q1)) / (2 * f))  # up from the turning point -Q1
c5 = below(a1, (Q1 - (-Q1)) / (2 * f))  # = c1: f (p(a) - p(c1)), step 2's state again (a closed cycle)
c7 = below(a1, 24 / f)  # beyond Q1: every turning point erased, the first loading to Q2
histories["fretting"] = [
    Step({"contact": "12.4"}, a1, mpf(0), [], (a1, 0)),
    Step({"tangential": "20.0"}, a1, Q1, [(f, a1, c1)], (c1, 1)),
    Step({"tangential": "4.0"}, a1, mpf(4), [(f, a1, c1), (-2 * f, a1, c2)], (c2, -1)),
    Step({"tangential": "-20.0"}, a1, -Q1, [(f, a1, c1), (-2 * f, a1, c3)], (c3, -1)),
    Step({"tangential": "-8.0"}, a1, mpf(-8), [(-f, a1, c1), (2 * f, a1, c4)], (c4, 1)),
    Step({"tangential": "20.0"}, a1, Q1, [(-f, a1, c1), (2 * f, a1, c5)], (c5, 1)),
    Step({"tangential": "24.0"}, a1, mpf(24), [(f, a1, c7)], (c7, 1)),
]

# (b) a straight step below f: every width the contact grows through sticks with g = dQ/dP. From the unloaded
# state (a first step may carry both loads) g = Q/P(a): q = k p(a) (the widths below c carry no force: p(c) = 0)
Qb_text, Qb = given(mpf("0.3") * P1)
histories["below_f"] = [Step({"contact": "12.4", "tangential": Qb_text}, a1, Qb, [(Qb / P1, a1, mpf(0))], (a1, 0))]
# after a preload to a0 = 10.5 the same end: only the widths (a0, a] are new, g = Q / (P(a) - P(a0))
ap = mpf("10.5")
gp = Qb / (P1 - pp.force(ap))
histories["below_f_preload"] = [
    Step({"contact": "10.5"}, ap, mpf(0), [], (ap, 0)),
    Step({"contact": "12.4", "tangential": Qb_text}, a1, Qb, [(gp, a1, ap)], (a1, 0)),
]

# (c) a normal increase at constant Q: the new widths stick with g = 0, the memory of a0 stays
Q0 = mpf(5)
c0 = below(a0, Q0 / f)
histories["normal_up"] = [
    Step({"contact": "11"}, a0, mpf(0), [], (a0, 0)),
    Step({"tangential": "5.0"}, a0, Q0, [(f, a0, c0)], (c0, 1)),
    Step({"contact": "12.4"}, a1, Q0, [(f, a0, c0)], (a1, 0)),
]

# (d) a straight step above f after a preload: dQ/dP = Q/(P(a) - P(a0)) > f, so the new widths take f and the
# rest, (k - f) dP, slips the widest old ones to f as well (theory.md §12): q = f (p(a) - p(c)), f (P(a) - P(c)) = Q
Qd = mpf(21)
cd = below(a1, Qd / f)
histories["above_f"] = [
    Step({"contact": "11"}, a0, mpf(0), [], (a0, 0)),
    Step({"contact": "12.4", "tangential": "21.0"}, a1, Qd, [(f, a1, cd)], (cd, 1)),
]

# what the histories claim of themselves: the numbers make the cases they are named for
P0 = pp.force(a0)
check("the reference: each step's |Q| < f P(a), every width found above c = 10",
      all(abs(s.Q) < f * pp.force(s.a) for h in histories.values() for s in h)
      and min(c1, c2, c4, c7, c0, cd) > pp.c, (c1, c2, c4, c7, c0, cd))
check("the reference: below_f's slopes below f, above_f's above f (the slip reaches below a0)",
      Qb / P1 < f and gp < f and Qd / (P1 - P0) > f and cd < a0, (Qb / P1, gp, Qd / (P1 - P0), cd))
# each step's terms carry its prescribed Q (the reference's widths and rules agree with each other)
for name, h in histories.items():
    err = max(abs(sum(g * (pp.force(u) - pp.force(lo)) for g, u, lo in s.terms) - s.Q) for s in h)
    check(f"the reference: {name}'s terms carry each step's Q", err < mpf(10) ** -40, err)


def memory(terms, tol):
    """The memory of a sum of terms: widths w_0 < .. < w_n and coefficients on (w_k, w_k+1], equal neighbours
    merged, zero pieces at either end left out (as the manifest writes it); widths within tol are one."""
    cuts = []
    for w in sorted({w for _, u, lo in terms for w in (u, lo)}):
        if not cuts or w - cuts[-1] > tol:
            cuts.append(w)

    def covers(lo, u, k):  # the term on (lo, u] holds the piece (cuts[k], cuts[k + 1]]
        return lo < cuts[k] + tol and u > cuts[k + 1] - tol

    g = [sum(c for c, u, lo in terms if covers(lo, u, k)) for k in range(len(cuts) - 1)]
    widths, coeffs = cuts[:1], []
    for k, gk in enumerate(g):
        if coeffs and abs(gk - coeffs[-1]) <= tol:
            widths[-1] = cuts[k + 1]
        else:
            widths.append(cuts[k + 1])
            coeffs.append(gk)
    while coeffs and abs(coeffs[0]) <= tol:
        widths.pop(0), coeffs.pop(0)
    while coeffs and abs(coeffs[-1]) <= tol:
        widths.pop(), coeffs.pop()
    return (widths, coeffs) if coeffs else ([], [])


lo_x, hi_x = mpf(LINE[0]), mpf(LINE[1])
xs = [lo_x + (hi_x - lo_x) * i / (LINE[2] - 1) for i in range(LINE[2])]
reference = {}  # the traction of each step at the line's points, and its scale f max p(a)
for name, h in histories.items():
    reference[name] = [([sum(g * (p(u, x) - p(lo, x)) for g, u, lo in s.terms) for x in xs],
                        f * max(abs(p(s.a, x)) for x in xs)) for s in h]
t_reference = time.time() - t_start


# --- the scenes, on both backends ------------------------------------------------------------------------------
def rel(u, v, scale):
    return abs(mpf(u) - v) / scale


measured = {}
for name, h in histories.items():
    for backend, bound, tight in (("exact", 1e-12, mpf("1e-25")), ("compiled", 1e-11, mpf("1e-14"))):
        folder = f"{name}_{backend}"
        with open(os.path.join(tmp, folder + ".scene"), "w") as out:
            out.write(scene(h, backend))
        t0 = time.time()
        rc, out, err = run("run", folder + ".scene", "-o", folder)
        t_run = time.time() - t0
        check(f"{folder}: the scene runs", rc == 0, err)
        if rc != 0:
            continue
        m = json.load(open(os.path.join(tmp, folder, "manifest.json")))
        check(f"{folder}: the manifest's backend and digits", m["backend"] == backend and
              m["digits"] == (30 if backend == "exact" else 17), (m["backend"], m["digits"]))
        with open(os.path.join(tmp, folder, "history.csv")) as fin:
            rows = [line.rstrip("\n").split(",") for line in fin][1:]
        check(f"{folder}: the manifest and history.csv have a record per step", len(m["steps"]) == len(h) and
              len(rows) == len(h), (len(m["steps"]), rows))
        worst_q, worst_m = mpf(0), {}
        for n, (s, ms, row, (q_ref, scale)) in enumerate(zip(h, m["steps"], rows, reference[name]), 1):
            where = f"{folder} step {n}"
            # the traction on the line against the memory's sum of normal pressures
            with open(os.path.join(tmp, folder, f"traction_step{n}.csv")) as fin:
                q = [line.strip().split(",") for line in fin][1:]
            xerr = max(abs(mpf(r[0]) - x) for r, x in zip(q, xs))
            e = max(abs(mpf(r[1]) - v) for r, v in zip(q, q_ref)) / scale
            worst_q = max(worst_q, e)
            check(f"{where}: the traction's points are the line's", len(q) == len(xs) and xerr < tight, xerr)
            check(f"{where}: traction = the reference to {bound:g} of f max p(a)", e < bound, f"{float(e):.3g}")
            # the manifest: the loads, the memory (and the force it carries by the reference's P), the zones
            Pa, fP = pp.force(s.a), f * pp.force(s.a)
            e_P, e_Q = rel(ms["P"], Pa, Pa), rel(ms["Q"], s.Q, abs(s.Q) or fP)  # Q relative to itself (or f P at 0)
            check(f"{where}: the manifest's a, P = P(a) of the reference, Q as prescribed",
                  rel(ms["a"], s.a, s.a) < tight and e_P < tight and e_Q < tight, (ms["a"], ms["P"], ms["Q"]))
            w_ref, g_ref = memory(s.terms, mpf("1e-35"))
            w, g = [mpf(v) for v in ms["memory"]["widths"]], [mpf(v) for v in ms["memory"]["coefficients"]]
            same = len(w) == len(w_ref) and len(g) == len(g_ref)
            e_w = max([abs(u - v) / s.a for u, v in zip(w, w_ref)] + [mpf(0)]) if same else mpf(1)
            e_g = max([abs(u - v) / f for u, v in zip(g, g_ref)] + [mpf(0)]) if same else mpf(1)
            check(f"{where}: the memory's widths and coefficients", same and e_w < tight and e_g < tight,
                  (ms["memory"], [str(v) for v in w_ref], [str(v) for v in g_ref]))
            carried = sum(g[k] * (pp.force(w[k + 1]) - pp.force(w[k])) for k in range(len(g)))
            e_T = abs(carried - s.Q) / fP
            check(f"{where}: the memory carries Q (the reference's P at its widths)", e_T < tight, float(e_T))
            stick, direction = s.stick
            zones = [("stick", -stick / 2, stick / 2, None)] if direction == 0 else [
                ("slip", -s.a / 2, -stick / 2, direction), ("stick", -stick / 2, stick / 2, None),
                ("slip", stick / 2, s.a / 2, direction)]
            got = ms["zones"]
            e_z = max([rel(z["x_left"], zr[1], s.a) for z, zr in zip(got, zones)] +
                      [rel(z["x_right"], zr[2], s.a) for z, zr in zip(got, zones)]) if len(got) == len(zones) else 1
            check(f"{where}: the zones (stick within |x| < c/2, slip outside in the traction's direction)",
                  [(z["kind"], z.get("direction")) for z in got] == [(z[0], z[3]) for z in zones] and e_z < tight,
                  (got, [(z[0], str(z[1]), str(z[2]), z[3]) for z in zones]))
            # history.csv: step,a,P,Q,x_left,x_right,stick_left,stick_right,slip,delta,cycle_from,energy
            e_h = max(rel(row[1], s.a, s.a), rel(row[2], Pa, Pa), rel(row[3], s.Q, fP), rel(row[4], -s.a / 2, s.a),
                      rel(row[5], s.a / 2, s.a), rel(row[6], -stick / 2, s.a), rel(row[7], stick / 2, s.a))
            check(f"{where}: history.csv's loads, contact, stick zone and slip", row[0] == str(n) and e_h < tight and
                  row[8] == str(direction), (row, float(e_h)))
            for key, v in (("P", e_P), ("Q", e_Q), ("widths", e_w), ("g", e_g), ("memory's Q", e_T), ("zones", e_z),
                           ("history.csv", e_h)):
                worst_m[key] = max(worst_m.get(key, mpf(0)), v)
        # the fretting cycle closes at step 6 (step 2's state again, Masing), no other step closes one
        cycles = [r[10] for r in rows]
        expected = ["", "", "", "", "", "2", ""] if name == "fretting" else [""] * len(h)
        check(f"{folder}: history.csv's closed cycles", cycles == expected, cycles)
        measured[folder] = (worst_q, worst_m, t_run)

for folder, (eq, em, t) in measured.items():
    print(f"{folder}: traction {float(eq):.2g} of f max p; " + ", ".join(f"{k} {float(v):.2g}" for k, v in em.items()) +
          f"; {t:.1f} s")
print(f"reference {t_reference:.1f} s, total {time.time() - t_start:.1f} s")
sys.exit(report())
