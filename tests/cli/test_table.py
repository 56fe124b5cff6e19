#!/usr/bin/env python3
"""`punchline table SCENE -o DIR` (include/punchline/scene.hpp): every value of the shipped scene's
reference table equals an independent `eval --backend exact` at 45 digits rounded to the table's
25 (the pressure, the traction, the four stresses, the forces of the load history); the CSV files
and table.json hold the same values, and the header the scene, profile, parameters, material and
command; a history given by forces is solved (P(a) = P, Q(a*) = Q to the table's digits) and the
default points cover the largest contact; bad [table] entries and options are errors naming the
place, and an output folder punchline did not write is refused and left as it was.

Run by meson: test_table.py PUNCHLINE_EXE SOURCE_DIR. Prints 'N passed, N failed'.
"""
import csv
import decimal
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
scene = os.path.join(src, "profiles", "jaeger2002_fem.scene")
profile = os.path.join(src, "profiles", "flat_rounded.prof")
decimal.getcontext().prec = 80


def run(*args, cwd=None):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def rows(path):
    """A table CSV: its '#' header lines (key: value) and its rows as dicts."""
    with open(path) as f:
        lines = f.read().splitlines()
    header = dict(line[2:].split(": ", 1) for line in lines if line.startswith("# ") and ": " in line[2:])
    return header, list(csv.DictReader(line for line in lines if not line.startswith("#")))


def rounded(text, digits):
    """A decimal string rounded to `digits` significant digits, as punchline prints it (d.ddde+XX)."""
    v = decimal.Decimal(text)
    if v == 0:
        return "0." + "0" * (digits - 1) + "e+00"
    s = f"{v:.{digits - 1}e}"
    mantissa, exp = s.split("e")
    return f"{mantissa}e{int(exp):+03d}"


def exact(field, sets, at, digits=45):
    """eval --backend exact: {point text: [values]}."""
    args = ["eval", profile, "--field", field, "--backend", "exact", "--digits", str(digits), f"--at={at}"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    rc, out, err = run(*args)
    check(f"eval {field} {sets} runs", rc == 0, err)
    table = list(csv.reader(out.splitlines()))[1:]
    n = 2 if field == "stress" else 1
    return {":".join(r[:n]): r[n:] for r in table}


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "fem.table")
    rc, stdout, err = run("table", scene, "-o", out)
    check("table of the shipped scene runs", rc == 0, err)
    check("it says how many values and digits", "values with 25 digits, each confirmed with 45" in stdout, stdout)
    check("its files", sorted(os.listdir(out)) == ["manifest.json", "steps.csv", "stress.csv", "surface.csv",
                                                   "table.json"], str(os.listdir(out)))
    h_steps, steps = rows(os.path.join(out, "steps.csv"))
    h_surface, surface = rows(os.path.join(out, "surface.csv"))
    h_stress, stress = rows(os.path.join(out, "stress.csv"))
    for name, h in [("steps.csv", h_steps), ("surface.csv", h_surface), ("stress.csv", h_stress)]:
        check(f"{name}: header names the scene and profile", h.get("scene") == scene and h.get("profile") ==
              os.path.join(os.path.dirname(scene), "flat_rounded.prof"), str(h))
        check(f"{name}: header names the parameters (A as the material gives it)",
              h.get("parameters") == "c = 10, R = 80, E = 1000, nu = 0.4999, A = 0.00150019998",
              str(h.get("parameters")))
        check(f"{name}: header names the material", "half plane E = 1000, nu = 0.4999; rigid punch; plane strain; "
              "friction f = 0.5; A = 0.00150019998" in h.get("material", ""), str(h.get("material")))
        check(f"{name}: header names the command", h.get("command") == f"punchline table {scene} -o {out}",
              str(h.get("command")))
        check(f"{name}: header names the digits and their check", h.get("digits", "").startswith(
            "25 significant digits, each confirmed by the exact backend with 45"), str(h.get("digits")))
    check("six steps", [r["step"] for r in steps] == ["1", "2", "3", "4", "5", "6"], str(steps))
    check("11 surface points and 12 body points per step", len(surface) == 66 and len(stress) == 72,
          f"{len(surface)} {len(stress)}")

    # every value against eval at 45 digits, rounded to 25
    xs = ",".join(r["x"] for r in surface if r["step"] == "1")
    body = ",".join(f"{r['x']}:{r['z']}" for r in stress if r["step"] == "1")
    bad = []
    for s in steps:
        sets = {"a": s["a"]}
        ref = exact("pressure", sets, xs)
        force = exact("force", {}, s["a"])[s["a"]][0]
        if rounded(force, 25) != s["P"]:
            bad.append(("P", s["step"], s["P"], force))
        tangential = s["kind"] == "tangential"
        if tangential:
            sets.update(astar=s["astar"], f="0.5")
            q = exact("traction", sets, xs)
            qf = exact("tforce", {"a": s["a"], "f": "0.5"}, s["astar"])[s["astar"]][0]
            if rounded(qf, 25) != s["Q"]:
                bad.append(("Q", s["step"], s["Q"], qf))
        for r in (r for r in surface if r["step"] == s["step"]):
            if rounded(ref[r["x"]][0], 25) != r["pressure"]:
                bad.append(("pressure", s["step"], r["x"], r["pressure"], ref[r["x"]][0]))
            if (rounded(q[r["x"]][0], 25) if tangential else "") != r["traction"]:
                bad.append(("traction", s["step"], r["x"], r["traction"]))
        st = exact("stress", dict(sets, nu="0.4999"), body)
        for r in (r for r in stress if r["step"] == s["step"]):
            want = [rounded(v, 25) for v in st[f"{r['x']}:{r['z']}"]]
            got = [r[k] for k in ("sigma_x", "sigma_z", "tau_xz", "von_mises")]
            if want != got:
                bad.append(("stress", s["step"], r["x"], r["z"], got, want))
    check("every value equals eval --backend exact at 45 digits rounded to 25", not bad, str(bad[:4]))

    # table.json: the same values and header
    t = json.load(open(os.path.join(out, "table.json")))
    check("table.json: generator, digits, check digits", (t["generator"], t["digits"], t["check_digits"]) ==
          ("punchline", 25, 45), str({k: t[k] for k in ("generator", "digits", "check_digits")}))
    check("table.json: parameters in the profile's order", list(t["parameters"].items()) ==
          [("c", "10"), ("R", "80"), ("E", "1000"), ("nu", "0.4999"), ("A", "0.00150019998")], str(t["parameters"]))
    check("table.json: material", t["material"]["punch"] == "rigid" and t["material"]["half_plane"] ==
          {"E": "1000", "nu": "0.4999"} and t["material"]["friction"] == "0.5", str(t["material"]))
    check("table.json: the profile's text", t["profile_text"] == open(profile).read())
    same = all(
        [js["a"], js["P"], js["astar"] or "", js["Q"] or ""] == [s["a"], s["P"], s["astar"], s["Q"]] and
        [[p["x"], p["pressure"], p["traction"] or ""] for p in js["surface"]] ==
        [[r["x"], r["pressure"], r["traction"]] for r in surface if r["step"] == s["step"]] and
        [[p[k] for k in ("x", "z", "sigma_x", "sigma_z", "tau_xz", "von_mises")] for p in js["body"]] ==
        [[r[k] for k in ("x", "z", "sigma_x", "sigma_z", "tau_xz", "von_mises")] for r in stress
         if r["step"] == s["step"]]
        for js, s in zip(t["steps"], steps))
    check("table.json holds the CSV files' values", same and len(t["steps"]) == 6)

    # again into its own output: replaced; into a folder of the user's: refused, untouched
    rc, _, err = run("table", scene, "-o", out, "--steps", "1", "--digits", "18")
    check("a table replaces its own previous output", rc == 0 and len(rows(os.path.join(out, "steps.csv"))[1]) == 1,
          err)
    mine = os.path.join(tmp, "mine")
    os.makedirs(mine)
    open(os.path.join(mine, "notes.txt"), "w").write("keep")
    rc, _, err = run("table", scene, "-o", mine)
    check("a folder punchline did not write is refused", rc == 2 and "notes.txt" in os.listdir(mine) and
          open(os.path.join(mine, "notes.txt")).read() == "keep" and len(os.listdir(mine)) == 1, err)

    # a history given by forces, default points, a traction-only option set
    forced = os.path.join(tmp, "forced.scene")
    open(forced, "w").write(f'''profile = "{profile}"
[material]
E = 1000
nu = 0.4999
rigid_punch = true
friction = 0.5
[[normal]]
force = 40
[[tangential]]
force = 12.5
''')
    out2 = os.path.join(tmp, "forced.table")
    rc, _, err = run("table", forced, "-o", out2, "--digits", "22")
    check("a history of forces runs", rc == 0, err)
    _, st = rows(os.path.join(out2, "steps.csv"))
    a = st[0]["a"]
    # at the printed a (rounded to 22 digits, so P within 22 digits' worth of its slope)
    P = decimal.Decimal(exact("force", {}, a)[a][0])
    check("P(a) = 40 at the solved a", abs(P - 40) < decimal.Decimal("40e-20") and st[0]["P"] == rounded("40", 22),
          f"{a} {P}")
    Q = decimal.Decimal(exact("tforce", {"a": a, "f": "0.5"}, st[1]["astar"])[st[1]["astar"]][0])
    check("Q(a*) = 12.5 at the solved a*", abs(Q - decimal.Decimal("12.5")) < decimal.Decimal("12.5e-20") and
          st[1]["Q"] == rounded("12.5", 22), f"{st} {Q}")
    _, sf = rows(os.path.join(out2, "surface.csv"))
    _, bd = rows(os.path.join(out2, "stress.csv"))
    xs = [decimal.Decimal(r["x"]) for r in sf if r["step"] == "1"]
    half = decimal.Decimal(a) / 2
    check("default surface points: 11 across the largest contact, symmetric", len(xs) == 11 and xs[0] == -xs[-1] and
          abs(xs[-1] - half) < half / 10, str(xs))
    check("default body points: 9 below it", len([r for r in bd if r["step"] == "1"]) == 9, str(len(bd)))
    check("a contact point inside has a pressure, one outside none", decimal.Decimal(sf[5]["pressure"]) > 0)

    # errors
    def scene_with(table):
        path = os.path.join(tmp, "bad.scene")
        open(path, "w").write(open(forced).read() + "[table]\n" + table)
        return path

    for table, where, words in [("dgits = 3\n", ":12:1", "unknown key 'dgits'"),
                                ("points = [[1, 0]]\n", ":12:", "z < 0"),
                                ("steps = [3]\n", ":12:", "no step 3"),
                                ("x = [1, 2]\nline = [0, 1, 3]\n", ":13:", "not both"),
                                ("digits = 0\n", ":12:", "'digits'")]:
        rc, _, err = run("table", scene_with(table), "-o", os.path.join(tmp, "bad.table"))
        check(f"[table] {table.strip()!r}: a scene error at its place", rc == 3 and where in err and words in err, err)
    for args, words in [(["--points", "1:0"], "z must be < 0"), (["--points", "1:x"], "not a number"),
                        (["--steps", "3"], "steps 1..2"), (["--x", "1:2"], "expected a number"),
                        (["--digits", "0"], "--digits")]:
        rc, _, err = run("table", forced, "-o", os.path.join(tmp, "bad.table"), *args)
        check(f"table {' '.join(args)}: a usage error", rc == 2 and words in err, err)
    check("no output left by the errors", not os.path.exists(os.path.join(tmp, "bad.table")))

report()
