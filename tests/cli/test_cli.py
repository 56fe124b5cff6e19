#!/usr/bin/env python3
"""The punchline command line: the interface checks of the engine-core issue.

Run by meson: test_cli.py PUNCHLINE_EXE SOURCE_DIR. Prints 'N passed, N failed' and exits non-zero
on any failure.
"""
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = sys.argv[1], os.path.abspath(sys.argv[2])
prof = lambda name: os.path.join(src, "profiles", name)


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def sig_digits(cell):
    mant = cell.split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    return len(mant)


def csv(out):
    rows = [line.split(",") for line in out.strip().splitlines()]
    return rows[0], rows[1:]


# derive prints every quantity
rc, out, err = run("derive", prof("flat_rounded.prof"))
check("derive rc", rc == 0, err)
for title in ["p'(s)", "P(a):", "p(a,x)", "K0(a)", "Ka(a)", "phi(a,w):", "phi'(a,w):", "vanishes identically"]:
    check("derive shows " + title, title in out)

# the acceptance command of the issue
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure",
                   "--at", "0.5,3,6", "--backend", "exact", "--digits", "40")
head, rows = csv(out)
check("pressure rc", rc == 0, err)
check("pressure header", head == ["x", "pressure"], str(head))
check("pressure rows", [r[0] for r in rows] == ["0.5", "3", "6"], str(rows))
check("40 digits", all(sig_digits(r[1]) == 40 for r in rows), str(rows))

# default precision: at least 17 significant digits; the paper's forces
rc, out, err = run("eval", prof("flat_rounded.prof"), "--field", "force", "--at", "10.8,11.6,12.4")
head, rows = csv(out)
check("force header", head == ["a", "force"])
check("force digits", all(sig_digits(r[1]) >= 17 for r in rows), str(rows))
want = [9.13305783679221, 26.5074382580304, 49.9061136779996]
check("paper forces", all(abs(float(r[1]) / w - 1) < 1e-13 for r, w in zip(rows, want)), str(rows))

# --at= with negative numbers, point lists
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at=-1.5,0,0.7")
head, rows = csv(out)
check("--at=negative", rc == 0 and [r[0] for r in rows] == ["-1.5", "0", "0.7"], out + err)
mirror_image = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "1.5")[1]
check("symmetric pressure", rc == 0 and rows[0][1][:12] == mirror_image.splitlines()[1].split(",")[1][:12])
# ranges LO:HI:N (exact values, printed as decimals where they terminate) and grids of points
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at=-1:1:5,3")
head, rows = csv(out)
check("--at range", rc == 0 and [r[0] for r in rows] == ["-1", "-0.5", "0", "0.5", "1", "3"] and
      abs(float(rows[0][1]) / float(rows[4][1]) - 1) < 1e-14 and rows[2][1] != rows[0][1], out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0:1:4,2:2:1")
check("--at range: a third, one value", rc == 0 and [r[0] for r in csv(out)[1]] ==
      ["0", "3.3333333333333333e-01", "6.6666666666666667e-01", "1", "2"], out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "potential", "--at=-8:8:3,-2:-1:2")
head, rows = csv(out)
check("--at grid", rc == 0 and [r[:2] for r in rows] == [[x, z] for z in ["-2", "-1"] for x in ["-8", "0", "8"]],
      out + err)
rc, out2, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "potential",
                    "--at=-8:-2,0:-2,8:-2,-8:-1,0:-1,8:-1")
check("--at grid = its points", rc == 0 and out2 == out, out2 + err)
# the points of --at are exact numbers until printed (about 350 bytes each): 1e7 at most, each range
# and grid bounded before a point is made
for at, says in [("0:1:0", "the count '0' must be an integer from 1"), ("0:1:2.5", "the count '2.5'"),
                 ("0:x:3", "'x' is not a number"), ("1:2", "expected a number or a range LO:HI:N"),
                 ("1,,2", "bad --at item ''"), ("0:1:200000000", "must be an integer from 1 to 10000000"),
                 ("0:1:6000000,2:3:6000000", "has 12000000 items: at most 10000000")]:
    rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", at)
    check(f"--at {at}: usage error", rc == 2 and out == "" and says in err, err)
# --digits is from 1 to 2000 on every command (-1 was taken: it is the default's mark inside)
for cmd in (["eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0"],
            ["plot", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0:1:3"]):
    for d in ("-1", "0", "2001"):
        rc, out, err = run(*cmd, "--digits", d)
        check(f"{cmd[0]} --digits {d}: usage error", rc == 2 and "--digits: must be between 1 and 2000" in err,
              err)
t0 = time.time()
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "stress", "--at",
                   "0:1:9000000,-2:-1:9000000")
check("--at grid of 8.1e13 points: refused at once", rc == 2 and "has 81000000000000 items: at most 10000000" in err
      and time.time() - t0 < 20, err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "stress", "--at", "1:2:3")
check("--at x:z expected", rc == 2 and "expected x:z (or a grid X1:X2:NX,Z1:Z2:NZ)" in err, err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "potential",
                   "--at=-0.4:-1.1,2:-0.5")
head, rows = csv(out)
check("potential columns", rc == 0 and head == ["x", "z", "re_phi", "im_phi"] and rows[0][:2] == ["-0.4", "-1.1"],
      out + err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "a=2", "--field", "dpotential", "--at=3:-1")
check("dpotential columns", rc == 0 and csv(out)[0] == ["x", "z", "re_dphi", "im_dphi"], out + err)
rc, out, err = run("eval", prof("rounded.prof"), "--field", "edge", "--at", "2")
head, rows = csv(out)
check("edge", rc == 0 and head == ["a", "k_left", "k_right"] and
      abs(float(rows[0][1]) / 0.1513192105941069678753 - 1) < 1e-18, out + err)
rc, out, err = run("eval", prof("rounded.prof"), "--field", "dforce", "--at", "1,1.5")
head, rows = csv(out)
check("dforce", rc == 0 and head == ["s", "dforce"] and float(rows[0][1]) == 0.0 and float(rows[1][1]) > 0, out + err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "a=2", "--field", "pressure", "--at", "0,0.3")
rows = csv(out)[1]
check("square edge is inf", rows[0][1] == "inf" and abs(float(rows[1][1]) / 0.305410547172963 - 1) < 1e-14, out)

# every shipped profile derives and evaluates
for name in ["hertz_edge.prof", "rounded.prof", "rounded_wedge.prof", "power.prof", "sympower.prof",
             "flat_rounded.prof", "flat_rounded_asym.prof"]:
    rc, out, err = run("derive", prof(name))
    check("derive " + name, rc == 0, err)
    rc, out, err = run("eval", prof(name), "--set", "a=12", "--field", "pressure", "--at", "0.1")
    check("eval " + name, rc == 0, err)

# usage errors: exit 2, message, no output
rc, out, err = run("eval", prof("rounded.prof"), "--set", "R2=3", "--field", "force", "--at", "1")
check("unknown --set", rc == 2 and out == "" and
      err.strip() == f"punchline: bad --set 'R2=3': {prof('rounded.prof')} has no parameter 'R2' "
                     "(did you mean 'R'?)", err)
# bad values and inputs: a message naming what is wrong, never numbers or a crash
for args, says in [(["--set", "a=-1", "--field", "pressure", "--at", "1"], "the contact length a must be > 0"),
                   (["--set", "a=2", "--set", "nu=5", "--field", "stress", "--at", "1:-1"], "nu must be in [0, 1/2]"),
                   (["--set", "a=2", "--set", "nu=-3", "--field", "stress", "--at", "1:-1"], "nu must be in [0, 1/2]"),
                   (["--field", "force", "--at", "2", "--digits", "0"], "must be between 1 and 2000"),
                   (["--field", "force", "--at", "2", "--digits", "2001"], "must be between 1 and 2000"),
                   (["--set", "a=2", "--set", "astar=-1", "--set", "f=0.5", "--field", "traction", "--at", "1"],
                    "astar must be >= 0")]:
    rc, out, err = run("eval", prof("rounded.prof"), *args)
    check(f"refused: {' '.join(args)}", rc == 2 and out == "" and says in err, out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--set", "nu=0.9", "--field", "stress",
                   "--at", "0:-1")
check("refused: a profile's own nu beyond 1/2", rc == 2 and "nu must be in [0, 1/2]" in err, out + err)
rc, out, err = run("eval", os.path.join(src, "profiles"), "--field", "force", "--at", "1")
check("a folder as the profile", rc == 2 and "is a folder, not a file" in err, err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "R", "--field", "force", "--at", "1")
check("bad --set", rc == 2 and err.strip() == "punchline: bad --set 'R': expected NAME=VALUE", err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "R=x", "--field", "force", "--at", "1")
check("bad --set value", rc == 2 and err.strip() == "punchline: bad --set 'R=x': 'x' is not a number", err)
rc, out, err = run("eval", prof("rounded.prof"), "--field", "strain", "--at", "1")
check("unknown field", rc == 2 and "unknown --field 'strain'" in err, err)
rc, out, err = run("export", prof("rounded.prof"), "--to", "python", "--field", "strain")
check("export: unknown field", rc == 2 and out == "" and "unknown --field 'strain' for export: one of" in err, err)
# a field of the mechanics brings the closed forms it reads, and only those
rc, out, err = run("export", prof("rounded.prof"), "--to", "python", "--field", "traction")
check("export --field traction", rc == 0 and "\ndef traction(" in out and "\ndef pressure(" in out and
      "\ndef potential(" not in out and "\ndef uz(" not in out and "\ndef tforce(" not in out, err)
# ux reads the force too (P checks a long line's table of the force left of each point), so the
# tangential force, which reads nothing else, comes with it; the stresses do not
rc, out, err = run("export", prof("rounded.prof"), "--to", "cpp", "--field", "ux")
check("export --field ux", rc == 0 and "inline void ux(" in out and "inline void uz(" in out and
      "inline void traction(" in out and "inline double force(" in out and "inline double tforce(" in out and
      "inline void stress(" not in out, err)
rc, out, err = run("eval", prof("rounded.prof"), "--field", "force")
check("missing --at", rc == 2, err)
rc, out, err = run("eval", prof("rounded.prof"), "--field", "pressure", "--at", "1")
check("pressure needs a", rc == 2 and "--set a=VALUE" in err, err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "a=2", "--field", "potential", "--at", "1:0.5")
check("potential z < 0", rc == 2 and "z must be < 0" in err, err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "a=2", "--set", "a=3", "--field", "pressure", "--at", "1")
check("--set of one name twice: refused, not the last one taken", rc == 2 and out == "" and
      "a is already set (to 2); give each name once" in err, err)
rc, out, err = run("frobnicate")
check("unknown subcommand: exit 2, the commands listed", rc == 2 and
      "no command 'frobnicate'; the commands are derive, eval, run" in err and "did you mean" not in err, err)
rc, out, err = run("evl", prof("rounded.prof"))
check("a mistyped subcommand: the nearest named", rc == 2 and "no command 'evl' (did you mean 'eval'?)" in err, err)
for sub in ["derive", "eval"]:
    rc, out, err = run(sub, "--help")
    check(sub + " --help", rc == 0 and "--set" in out, out + err)
rc, out, err = run("--help")
check("--help", rc == 0 and "derive" in out and "eval" in out)

with tempfile.TemporaryDirectory() as tmp:
    def write(text):
        path = os.path.join(tmp, "p.prof")
        with open(path, "w") as f:
            f.write(text)
        return path

    # profile errors: exit 3, FILE:LINE:COL
    p = write("param A = 1\nparam R = 2\ngap = hertz(R) + wobble(R)\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1")
    check("profile error", rc == 3 and out == "" and err.strip() == f"{p}:3:18: unknown function 'wobble'", err)
    rc, out, err = run("derive", p)
    check("profile error in derive", rc == 3 and out == "", err)
    # found by fuzzing: GiNaC's reader threw past the profile error (internal error, exit 1)
    p = write("param A = 1\nparam R = 2\ngap = hertz(R)^2^2\n")
    rc, out, err = run("derive", p)
    check("chained powers", rc == 3 and err.strip() == f"{p}:3:7: a^b^c is ambiguous: write (a^b)^c or a^(b^c)", err)
    # found by fuzzing: GiNaC evaluated 9^9e999 exactly as it read it (a hang)
    p = write("param A = 1\nparam R = 2\nlet k = 9^9e999\ngap = hertz(R)*k\n")
    rc, out, err = run("derive", p)
    check("huge power", rc == 3 and err.strip() ==
          f"{p}:3:9: a power in the expression is too large to compute exactly (over 100000 digits)", err)
    p = write("param A = 1\nparam c = 10\nparam R = 80\nlet b = (a + c)/0\ngap = rounded(b, R)\n")
    rc, out, err = run("derive", p)
    check("division by zero", rc == 3 and err.strip() == f"{p}:4:9: the expression divides by zero", err)
    # a profile the kernel generator finds not admissible (deriving the edge factors the compiled
    # pressure needs): exit 4 with the reason, as from the exact backend, not a compile failure
    p = write("param C = 1\nparam alpha = 1/2\nparam A = 1\ngap = power(alpha, C) + sympower(3/2, C)\n")
    rc, out, err = run("eval", p, "--field", "pressure", "--set", "a=2", "--at=0.3", "--backend", "compiled")
    check("not admissible in the generator", rc == 4 and err.strip() ==
          "punchline: not admissible: power(alpha,C): the edge factor is unbounded for alpha <= 1/2 (p ~ xi^(alpha-1))"
          and out == "", err)
    # a formula as a user writes it (theory.md §11): a crowned roller centred in its frame
    p = write("param A = 0.0015\nparam k = 0.02\nparam L = 8\nframe x0 = -a/2\nedges smooth smooth\n"
              "gap = k*(1 - cos(x/L)) + x^2/400\n")
    rc, out, err = run("derive", p)
    check("derive names each formula term's route", rc == 0 and "a polynomial: the closed forms" in out and
          "no closed form: integrated from its slope" in out and "slope_cauchy(" in out, out + err)
    rc, out, err = run("eval", p, "--field", "pressure", "--set", "a=6", "--at", "-2.9,0,1.5")
    head, rows = csv(out)
    check("eval of an integrated formula on the compiled backend, no warning", rc == 0 and len(rows) == 3 and
          err == "" and all(float(r[1]) > 0 for r in rows), out + err)
    rc, out2, err = run("eval", p, "--field", "pressure", "--set", "a=6", "--at", "-2.9,0,1.5", "--backend", "exact")
    _, exact_rows = csv(out2)
    scale = max(abs(float(r[1])) for r in exact_rows)
    check("compiled formula pressure equals the exact one to 1e-12", rc == 0 and len(exact_rows) == 3 and
          all(abs(float(u[1]) - float(v[1])) <= 1e-12 * scale for u, v in zip(rows, exact_rows)), out + out2 + err)
    # symmetric: the same pressure at mirror-image points
    rc, out2, err = run("eval", p, "--field", "pressure", "--set", "a=6", "--at", "2.9,-1.5", "--backend", "exact")
    _, rows2 = csv(out2)
    check("symmetric formula, symmetric pressure", rc == 0 and len(rows2) == 2 and
          all(abs(float(u) - float(v)) <= 1e-16 * abs(float(v)) for u, v in [(rows2[0][1], exact_rows[0][1]),
                                                                             (rows2[1][1], exact_rows[2][1])]),
          out + out2 + err)
    rc, out, err = run("export", p, "--to", "cpp")
    check("cpp export carries the slope integrals", rc == 0 and "slope_cauchy(" in out and
          "PUNCHLINE_RUNTIME_SLOPE_DOUBLE" in out, err)
    rc, out, err = run("export", p, "--to", "python")
    check("python export refuses an integrated formula", rc == 2 and out == "" and "no closed form" in err, err)
    rc, out, err = run("export", p, "--to", "latex")
    check("latex export prints the integrals", rc == 0 and "\\int_0^1" in out, err)
    p = write("param A = 1\ngap = log(xi)\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1")
    check("formula infinite at an edge", rc == 3 and out == "" and err.strip() ==
          f"{p}:2:7: the formula term 'log(xi)' is not finite at the contact edge xi = 0", err)
    # a kink inside the contact (abs of an argument that changes sign): its integrals would not converge
    p = write("param A = 1\nparam C = 0.1\ngap = xi^2 + C*abs(xi - 1)^3\n")
    rc, out, err = run("eval", p, "--field", "pressure", "--set", "a=2", "--at", "0.5")
    check("formula with a kink inside the contact", rc == 3 and out == "" and
          err.startswith(f"{p}:3:7: the formula term") and "has a kink inside the contact: abs(" in err and
          "between xi = 0.984375 and 1.01562" in err, err)
    p = write("param A = 1\nparam C = 0.1\ngap = xi^2 + C*abs(xi + 1)^3\n")
    rc, out, err = run("eval", p, "--field", "pressure", "--set", "a=2", "--at", "0.5", "--backend", "exact")
    check("a kink beyond the contact is none", rc == 0 and len(csv(out)[1]) == 1, out + err)
    rc, out, err = run("eval", os.path.join(tmp, "missing.prof"), "--field", "force", "--at", "1")
    check("missing file", rc == 2 and "cannot open profile" in err, err)
    # inputs are regular files of at most 4 MiB, refused before they are read: /dev/zero grew the
    # process by 200 MB/s until it ran out of memory; a pipe would wait for a writer for ever
    fifo = os.path.join(tmp, "pipe.prof")
    os.mkfifo(fifo)
    big = write("param A = 1\ngap = hertz(1)\n" + "# padding\n" * 500000)
    for what, path, says in [("/dev/zero", "/dev/zero", "profile '/dev/zero' is not a regular file"),
                             ("a pipe", fifo, f"profile '{fifo}' is not a regular file"),
                             ("5 MB", big, f"profile '{big}' is larger than 4 MiB, the limit for an input")]:
        t0 = time.time()
        rc, out, err = run("eval", path, "--set", "a=1", "--field", "pressure", "--at", "0.5")
        check(f"a profile that is {what}: refused at once", rc == 2 and says in err and out == "" and
              time.time() - t0 < 20, err)
    zero_scene = os.path.join(tmp, "zero.scene")
    with open(zero_scene, "w") as f:
        f.write('profile = "/dev/zero"\n[[normal]]\ncontact = 1\n')
    rc, out, err = run("run", zero_scene, "-o", os.path.join(tmp, "zero.out"))
    check("a scene whose profile is /dev/zero: its line and column", rc == 3 and
          f"{zero_scene}:1:11: profile '/dev/zero' is not a regular file" in err, err)
    rc, out, err = run("run", "/dev/zero", "-o", os.path.join(tmp, "zero.out"))
    check("/dev/zero as the scene", rc == 2 and "scene '/dev/zero' is not a regular file" in err, err)
    bom_scene = os.path.join(tmp, "bom.scene")
    with open(bom_scene, "w") as f:
        f.write(f'\ufeffprofile = "{prof("flat_rounded.prof")}"\n[material]\nE = 1000\nnu = 0.3\nrigid_punch = true\n'
                '[[normal]]\ncontact = 12.4\n')
    bom_prof = write("\ufeffparam A = 1\ngap = hertz(1)\n")
    rc, out, err = run("eval", bom_prof, "--set", "a=1", "--field", "pressure", "--at", "0.5")
    rc2, out2, err2 = run("run", bom_scene, "-o", os.path.join(tmp, "bom.out"))
    check("a byte-order mark is skipped in a profile and in a scene alike", rc == 0 and rc2 == 0, err + err2)

    # not admissible: exit 4, no output
    p = write("param A = 0.7\nparam R = 3\ngap = mirror(hertz(R))\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1,2")
    check("negative p'(s)", rc == 4 and out == "" and re.search(r"p'\(s\) = -[0-9.e-]+ < 0 at s = ", err), err)
    p = write("param A = 0.7\nparam R = 3\nparam P0 = -0.5\nedges square square\ngap = hertz(R) + flat(P0)\n")
    rc, out, err = run("eval", p, "--set", "a=2", "--field", "pressure", "--at", "1")
    check("negative pressure", rc == 4 and out == "" and
          re.search(r"p = -[0-9.e-]+ < 0 at x = [0-9.]+ \(a = 2\)", err), err)
    p = write("param A = 0.7\nparam C = 0.2\nparam b = 2.05\nparam R = 0.01\ngap = power(1.5, C) - rounded(b, R)\n")
    rc, out, err = run("eval", p, "--set", "a=2", "--field", "pressure", "--at", "1")
    check("separation", rc == 4 and out == "" and
          re.search(r"the surface penetrates the punch at x = [0-9.]+ \(a = 2\): gap -[0-9.e+-]+ <= 0, "
                    r"the separation condition fails", err), err)
    rc, out, err = run("check", p, "--at", "2")
    check("check separation", rc == 4 and "separation condition fails" in err, err)
    p = write("param A = 0.7\nparam R = -3\ngap = hertz(R)\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1")
    check("non-physical parameter", rc == 4 and "hertz(R): R must be > 0 (it is -3)" in err, err)
    p = write("param A = 0.7\nparam R = 3\nedges smooth smooth\ngap = hertz(R)\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1")
    check("smooth smooth impossible", rc == 4 and "'edges smooth smooth' cannot hold at a = 1" in err, err)
    rc, out, err = run("eval", prof("flat_rounded_asym.prof"), "--set", "R2=-1", "--field", "force", "--at", "12")
    check("asym non-physical", rc == 4, err)
    rc, out, err = run("eval", prof("flat_rounded_asym.prof"), "--field", "force", "--at", "9")
    check("empty solve interval", rc == 4 and "empty solve interval for 'b1'" in err, err)
    p = write("param A = 0.7\nparam R = 3\nsolve u in (0.1, 0.2)\nedges smooth smooth\n"
              "gap = rounded(u, R) + mirror(rounded(1, R))\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "2")
    check("no root", rc == 4 and "no root of the limit condition K_left = K_right for 'u' in (0.1, 0.2)" in err, err)
    p = write("param A = 0.7\nparam R = 3\nsolve u in (0, a)\ngap = hertz(R)\n")
    rc, out, err = run("eval", p, "--field", "force", "--at", "1")
    check("an unused 'solve'", rc == 3 and f"{p}:3:1: solve 'u': the gap does not depend on it" in err, err)

# a 'solve' interval that holds a root near a only: the message says why smaller widths matter
with tempfile.TemporaryDirectory() as tmp:
    const = os.path.join(tmp, "const.prof")
    with open(prof("flat_rounded_asym.prof")) as f, open(const, "w") as g:
        g.write(f.read().replace("solve b1 in (c, a)", "solve b1 in (5.0001, 5.9999)"))
    rc, out, err = run("eval", const, "--set", "c=5", "--field", "force", "--at", "6")
    check("constant solve bounds: why widths below a are solved", rc == 4 and "in (5.0001, 5.9999)" in err and
          "superposes every contact width 0 < s < a" in err and "such as (c, a)" in err, err)

# the contact's edges (and a 'solve' profile's unknown) on both backends
for backend in ["compiled", "exact"]:
    rc, out, err = run("eval", prof("flat_rounded_asym.prof"), "--field", "frame", "--at", "10.5,12.4",
                       "--backend", backend)
    head, rows = csv(out) if rc == 0 else ([], [])
    ok = head == ["a", "x_left", "x_right", "b1"] and len(rows) == 2
    for r in rows:  # the right rounding starts at c/2 = 5: x_left = c/2 - b1, x_right = x_left + a
        a, xl, xr, b1 = map(float, r)
        ok = ok and abs(xl - (5 - b1)) < 1e-12 * a and abs(xr - xl - a) < 1e-12 * a and 10 < b1 < a
    check(f"--field frame, {backend}", ok, out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--field", "frame", "--at", "12.4")
check("--field frame, centred", rc == 0 and csv(out)[0] == ["a", "x_left", "x_right"] and
      [float(v) for v in csv(out)[1][0][1:]] == [-6.2, 6.2], out + err)

# compiled backend (generated kernels, double precision)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0.5,3",
                   "--backend", "compiled")
head, rows = csv(out)
check("compiled pressure", rc == 0 and head == ["x", "pressure"] and sig_digits(rows[0][1]) == 17 and
      abs(float(rows[0][1]) / 2.7916268227473540456 - 1) < 1e-12, out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0",
                   "--backend", "compiled", "--digits", "30")
check("compiled digits", rc == 2 and "--digits <= 17" in err, err)
# the quadrature backend: its tolerance, and what it refuses
fr = ["eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0.5,3"]
rc, out, err = run(*fr, "--backend", "quadrature", "--tol", "1e-4")
loose = [float(r[1]) for r in csv(out)[1]] if rc == 0 else []
rc2, out2, err2 = run(*fr, "--backend", "quadrature")
tight = [float(r[1]) for r in csv(out2)[1]] if rc2 == 0 else []
check("quadrature backend: --tol 1e-4 within 1e-4, the default within 1e-12 of the closed forms",
      len(loose) == 2 and len(tight) == 2 and abs(tight[0] / 2.7916268227473540456 - 1) < 1e-12 and
      abs(loose[0] / 2.7916268227473540456 - 1) < 1e-4, out + err + out2 + err2)
for extra, want in [(["--backend", "compiled", "--tol", "1e-6"], "--tol is the quadrature backend's"),
                    (["--backend", "quadrature", "--tol", "0.5"], "--tol"),
                    (["--backend", "compiled", "--with-error"], "--with-error is the quadrature backend's"),
                    (["--backend", "quadrature", "--digits", "20"], "--digits <= 17")]:
    rc, out, err = run(*fr, *extra)
    check(f"quadrature backend refuses {' '.join(extra)}", rc == 2 and want in err and out == "", out + err)
# the error estimate: a column per value, at least the true error (the exact value) up to the rounding
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "-6.1",
                   "--backend", "quadrature", "--tol", "1e-3", "--with-error")
head, rows = csv(out) if rc == 0 else ([], [])
ok = head == ["x", "pressure", "err_pressure"] and len(rows) == 1
if ok:
    got, estimate, want = float(rows[0][1]), float(rows[0][2]), 3.6335960159744574998
    ok = abs(got - want) - 1e-15 * want <= estimate < 1e-3 * want and estimate > 1e-12 * want
check("quadrature backend: --with-error bounds the error of --tol 1e-3", ok, out + err)
with tempfile.TemporaryDirectory() as tmp:
    wedge = os.path.join(tmp, "wedge.prof")
    with open(wedge, "w") as f:
        f.write("param A = 1\nframe x0 = -a/2\nedges smooth smooth\ngap = sympower(1, 0.3)\n")
    rc, out, err = run("eval", wedge, "--set", "a=2", "--field", "pressure", "--at", "0.5", "--backend", "quadrature")
    check("quadrature backend refuses a slope that jumps", rc == 2 and "slope that jumps at xi" in err, out + err)

# no --backend: compiled where it exists (17 digits of a double), exact otherwise (20 digits)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "0.5,3")
head, rows = csv(out)
check("default backend: compiled for the pressure", rc == 0 and all(sig_digits(r[1]) == 17 for r in rows) and
      abs(float(rows[0][1]) / 2.7916268227473540456 - 1) < 1e-12, out + err)
rc, out, err = run("eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure", "--at", "3",
                   "--digits", "25")
check("default backend: exact beyond 17 digits", rc == 0 and sig_digits(csv(out)[1][0][1]) == 25, out + err)
# every field on the three backends, the same values (1e-12 of the largest): none is missing from one
every = {"dforce": ("0.5,1.5,1.9", []), "force": ("1.5,2", []), "pressure": ("0.1,1.5", []), "edge": ("2", []),
         "potential": ("1:-0.5,3:-1", []), "dpotential": ("1:-0.5,3:-1", []),
         "traction": ("0.1,1.5", ["--set", "astar=1.5", "--set", "f=0.5"]),
         "tforce": ("0,1.5,1.99", ["--set", "f=0.5"]),
         "uz": ("-1,0.5,3", ["--set", "xref=4", "--set", "astar=1.5", "--set", "f=0.5", "--set", "beta=0.2"]),
         "ux": ("-1,0.5,3", ["--set", "astar=1.5", "--set", "f=0.5", "--set", "xref=4", "--set", "nu=0.3"]),
         "stress": ("1:-0.5,3:-1", ["--set", "nu=0.3"])}
rc, out, err = run("eval", "--help")
for field, (at, extra) in every.items():
    args = ["eval", prof("rounded.prof"), "--set", "a=2", *extra, "--field", field, "--at=" + at]
    rc2, out2, err2 = run(*args, "--backend", "exact")
    for backend in ["compiled", "quadrature"]:
        rc1, out1, err1 = run(*args, "--backend", backend)
        ok = rc1 == 0 and rc2 == 0
        if ok:
            first = 2 if field in ("potential", "dpotential", "stress") else 1
            v1 = [float(c) for r in csv(out1)[1] for c in r[first:]]
            v2 = [float(c) for r in csv(out2)[1] for c in r[first:]]
            ok = len(v1) == len(v2) and max(abs(x - y) for x, y in zip(v1, v2)) <= 1e-12 * max(abs(y) for y in v2)
        check(f"--field {field} on the {backend} and exact backends", ok, out1 + err1 + out2 + err2)
check("every field is listed in the help", all(f in out for f in every), out)
# traction at square edges: +-inf with the sign of f (K(a) - K(a*)), or of the edge's own side
with tempfile.TemporaryDirectory() as tmp:
    ss = os.path.join(tmp, "ss.prof")
    with open(ss, "w") as f:
        f.write("param A = 0.7\nparam R = 3\nparam P0 = 0.5\nedges square square\ngap = hertz(R) + flat(P0)\n")
    for name, path, at, want in [("rounded_wedge", prof("rounded_wedge.prof"), "0,1", ["inf", None]),
                                 ("square square", ss, "0,1.5,2", ["inf", "-inf", "inf"])]:
        for backend in ["compiled", "exact", "quadrature"]:
            rc, out, err = run("eval", path, "--set", "a=2", "--set", "astar=1.5", "--set", "f=0.5",
                               "--field", "traction", "--at", at, "--backend", backend)
            got = [r[1] for r in csv(out)[1]] if rc == 0 else []
            ok = rc == 0 and all(w is None or g == w for g, w in zip(got, want)) and "nan" not in got
            check(f"traction at square edges, {name}, {backend}", ok, out + err)
rc, out, err = run("eval", prof("hertz_edge.prof"), "--set", "a=2", "--field", "tforce", "--at", "1", "--set", "f=0.5")
check("default backend: compiled for tforce too", rc == 0 and sig_digits(csv(out)[1][0][1]) == 17, out + err)
with tempfile.TemporaryDirectory() as tmp:
    solve = os.path.join(tmp, "solve.prof")
    with open(solve, "w") as f:
        f.write("param A = 0.7\nparam R = 3\nparam c = 1\nsolve u in (c, a)\nframe x0 = c/2 - u\n"
                "edges smooth smooth\ngap = rounded(u, R) + mirror(rounded(c + a - u, R))\n")
    # a 'solve' profile on the compiled backend (the default): the unknown solved in double
    # (dforce only: each force or pressure call checks admissibility on the exact backend, ~25 s
    # for this profile; the unit tests compare the compiled fields of a 'solve' profile)
    for field, at in [("dforce", "1.2,1.5,2")]:
        args = ["eval", solve, "--set", "a=2", "--field", field, "--at=" + at]
        rc1, out1, err1 = run(*args)
        rc2, out2, err2 = run(*args, "--backend", "exact")
        ok = rc1 == 0 and rc2 == 0
        if ok:
            v1, v2 = [float(r[1]) for r in csv(out1)[1]], [float(r[1]) for r in csv(out2)[1]]
            ok = all(sig_digits(r[1]) == 17 for r in csv(out1)[1]) and \
                max(abs(x - y) for x, y in zip(v1, v2)) <= 1e-12 * max(abs(y) for y in v2)
        check(f"'solve' profile, compiled {field} equals exact", ok, out1 + err1 + out2 + err2)

# shipped profiles run on kernels built into the library: no compiler, nothing cached; an edited
# copy of one needs the compiler (which here fails, with its message)
with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ, PUNCHLINE_CXX="/bin/false", PUNCHLINE_CACHE=os.path.join(tmp, "cache"))
    args = ["--set", "a=2", "--field", "pressure", "--at", "0.5", "--backend", "compiled"]
    p = subprocess.run([exe, "eval", prof("power.prof"), *args], capture_output=True, text=True, env=env)
    check("built-in kernels need no compiler", p.returncode == 0 and not os.path.exists(env["PUNCHLINE_CACHE"]),
          p.stdout + p.stderr)
    edited = os.path.join(tmp, "power.prof")
    with open(prof("power.prof")) as f, open(edited, "w") as g:
        g.write(f.read() + "# edited\n")
    p = subprocess.run([exe, "eval", edited, *args], capture_output=True, text=True, env=env)
    check("an edited profile is compiled at run time", p.returncode != 0 and
          "compiling the generated kernels failed (/bin/false" in p.stderr and p.stdout == "", p.stdout + p.stderr)

# a compiler that hangs is stopped after $PUNCHLINE_COMPILE_TIMEOUT (exit 6 when the compiled
# backend was asked for, else the exact backend with a warning); an unwritable cache is replaced
# by a temporary one for the run
with tempfile.TemporaryDirectory() as tmp:
    slow = os.path.join(tmp, "slow-cxx")
    with open(slow, "w") as f:
        f.write("#!/bin/sh\nsleep 60\n")
    os.chmod(slow, 0o755)
    edited = os.path.join(tmp, "edited.prof")
    with open(prof("rounded.prof")) as f, open(edited, "w") as g:
        g.write(f.read() + "# edited\n")
    env = dict(os.environ, PUNCHLINE_CXX=slow, PUNCHLINE_COMPILE_TIMEOUT="1", PUNCHLINE_CACHE=os.path.join(tmp, "c"))
    args = [exe, "eval", edited, "--set", "a=2", "--field", "pressure", "--at", "0.5"]
    t0 = time.time()
    p = subprocess.run(args + ["--backend", "compiled"], capture_output=True, text=True, env=env)
    check("a hanging compiler: stopped, exit 6", p.returncode == 6 and "did not finish within 1 s" in p.stderr and
          time.time() - t0 < 30 and p.stdout == "", p.stdout + p.stderr)
    p = subprocess.run(args, capture_output=True, text=True, env=env)
    check("a hanging compiler: the exact backend instead",
          p.returncode == 0 and "using the exact backend" in p.stderr and
          abs(float(csv(p.stdout)[1][0][1]) / 0.2564687753115677103 - 1) < 1e-15, p.stdout + p.stderr)
    notes = os.path.join(tmp, "notes.txt")
    open(notes, "w").close()
    scratch = os.path.join(tmp, "tmpdir")  # where the temporary cache goes: nothing else writes there
    os.mkdir(scratch)
    env = dict(os.environ, PUNCHLINE_CACHE=os.path.join(notes, "cache"), TMPDIR=scratch)
    p = subprocess.run(args, capture_output=True, text=True, env=env)
    check("an unwritable cache: a temporary one, with a warning", p.returncode == 0 and "cannot be written" in p.stderr
          and scratch in p.stderr and csv(p.stdout)[1], p.stdout + p.stderr)
    check("the temporary cache is removed", os.listdir(scratch) == [], str(os.listdir(scratch)))

for field, at, extra in [("traction", "0,3", ["--set", "astar=10.8", "--set", "f=0.5"]),
                         ("stress", "0:-3,5:-1", ["--set", "astar=10.8", "--set", "f=0.5"])]:
    args = ["eval", prof("flat_rounded.prof"), "--set", "a=12.4", *extra, "--field", field, "--at", at]
    rc1, out1, err1 = run(*args, "--backend", "exact")
    rc2, out2, err2 = run(*args, "--backend", "compiled")
    ok = rc1 == 0 and rc2 == 0
    if ok:
        for r1, r2 in zip(csv(out1)[1], csv(out2)[1]):
            for v1, v2 in zip(r1[2 if field == "stress" else 1:], r2[2 if field == "stress" else 1:]):
                ok = ok and abs(float(v1) - float(v2)) <= 1e-12 * max(1.0, abs(float(v1)))
    check("compiled " + field + " = exact", ok, out1 + err1 + out2 + err2)

# a double route that overflows (the pressure at a = 1e154 was -inf, at 1e308 NaN, exit 0): its points
# evaluated on the exact backend with a warning; a value no double holds refused; an infinite value
# where the field is infinite (a square edge) kept, without a warning
fr = prof("flat_rounded.prof")
rc, exact_out, err = run("eval", fr, "--set", "a=1e154", "--field", "pressure", "--at", "0.5,6", "--backend", "exact")
rc2, out, err2 = run("eval", fr, "--set", "a=1e154", "--field", "pressure", "--at", "0.5,6")
ok = rc == 0 and rc2 == 0
if ok:
    ok = all(abs(float(x[1]) / float(y[1]) - 1) < 1e-15 for x, y in zip(csv(out)[1], csv(exact_out)[1]))
check("a = 1e154: the exact backend's values", ok and "overflowed at 2 points" in err2 and
      "evaluated on the exact backend" in err2, out + err2)
for args, says in [(["--field", "pressure", "--at", "0.5"], "pressure = 4.1661112407160544e+308 at point 1 is beyond"),
                   (["--field", "force", "--at", "1e308"], "force = 3.2720561169678538e+616 at point 1 is beyond"),
                   (["--field", "pressure", "--at=-7:7:2001"], "overflow at 2001 of the 2001 points")]:
    rc, out, err = run("eval", fr, "--set", "a=1e308", *args)
    check(f"a = 1e308, {args[1]} at {args[-1]}: refused", rc == 2 and out == "" and says in err, out + err)
rc, out, err = run("eval", prof("hertz_edge.prof"), "--set", "a=1", "--field", "pressure", "--at", "0,0.5")
check("a square edge's inf is kept, without a warning", rc == 0 and csv(out)[1][0][1] == "inf" and err == "",
      out + err)
with tempfile.TemporaryDirectory() as tmp:
    big = os.path.join(tmp, "big.scene")
    with open(big, "w") as f:
        f.write(f'profile = "{fr}"\n[material]\nE = 1000\nnu = 0.4999\nrigid_punch = true\n[[normal]]\n'
                'contact = 1e308\n')
    rc, out, err = run("run", big, "-o", os.path.join(tmp, "big.out"))
    check("run prints a force beyond the doubles as the manifest has it", rc == 0 and "P = 3.27206e+616" in out,
          out + err)
    # a scene's compiled outputs (pressure and traction lines, a stress grid, a displacement line) at
    # a contact where the doubles overflow: the exact backend's values, each output warned about
    body = (f'profile = "{fr}"\nBACKEND\n[material]\nE = 1000\nnu = 0.4999\nrigid_punch = true\nfriction = 0.5\n'
            '[[normal]]\ncontact = 1e154\n[[tangential]]\nstick = 9e153\n'
            '[[output]]\nfield = "pressure"\nsteps = [1]\nx = [0, 3e153]\n'
            '[[output]]\nfield = "traction"\nsteps = [2]\nx = [0, 1e153]\n'
            '[[output]]\nfield = "stress"\nsteps = [2]\ngrid = { x = [-1e153, 1e153, 3], z = [-1e153, -1e152, 2] }\n'
            '[[output]]\nfield = "uz"\nsteps = [1]\nx = [0, 1e153]\nxref = 1e155\n')
    results = {}
    for backend in ("compiled", "exact"):
        path = os.path.join(tmp, f"{backend}.scene")
        with open(path, "w") as f:
            f.write(body.replace("BACKEND", f'backend = "{backend}"'))
        rc, out, err = run("run", path, "-o", os.path.join(tmp, f"{backend}.out"))
        results[backend] = (rc, err, {n: csv(open(os.path.join(tmp, f"{backend}.out", n)).read())[1]
                                      for n in ("pressure_step1.csv", "traction_step2.csv", "stress_step2.csv",
                                                "uz_step1.csv")} if rc == 0 else {})
    (rc1, err1, got), (rc2, err2, want) = results["compiled"], results["exact"]
    ok = rc1 == 0 and rc2 == 0 and all(
        abs(float(x) / float(y) - 1) < 1e-15 for n in want for r1, r2 in zip(got[n], want[n]) for x, y in zip(r1, r2)
        if float(y) != 0)
    check("a scene at contact = 1e154 on the compiled backend: the exact values", ok, err1 + err2)
    check("a scene at contact = 1e154: each output that overflowed is named", all(
        f"{n}: the compiled backend's doubles overflowed" in err1 for n in ("pressure_step1.csv", "traction_step2.csv",
                                                                          "stress_step2.csv", "uz_step1.csv")), err1)

# mechanics fields (issue: friction, displacements, stresses)
fr = prof("flat_rounded.prof")
rc, out, err = run("eval", fr, "--set", "a=12.4", "--set", "astar=11.6", "--set", "f=0.5", "--field", "traction",
                   "--at=-6,0,5.5")
head, rows = csv(out)
check("traction", rc == 0 and head == ["x", "traction"] and len(rows) == 3, out + err)
rc, out, err = run("eval", fr, "--set", "a=12.4", "--set", "f=0.5", "--field", "tforce", "--at", "11.6,0")
head, rows = csv(out)
check("tforce", rc == 0 and head == ["astar", "tforce"] and
      abs(float(rows[1][1]) / (0.5 * 49.9061136779996) - 1) < 1e-13, out + err)
rc, out, err = run("eval", fr, "--set", "a=12.4", "--set", "xref=50", "--field", "uz", "--at=-10,0,10,50",
                   "--backend", "exact")
head, rows = csv(out)
check("uz", rc == 0 and head == ["x", "uz"] and rows[0][1] == rows[2][1] and float(rows[3][1]) == 0.0, out + err)
rc, out, err = run("eval", prof("rounded.prof"), "--set", "a=2", "--set", "xref=4", "--field", "ux", "--at", "1")
check("ux needs the coupling", rc == 2 and "--set nu=VALUE" in err and "--set beta=VALUE" in err, err)
for field, extra in [("uz", []), ("ux", ["--set", "astar=10.8", "--set", "f=0.5"])]:
    args = ["eval", fr, "--set", "a=12.4", "--set", "xref=50", *extra, "--field", field,
            "--at=-30,-10,-6.3,0,6.1,10,50"]
    rc1, out1, err1 = run(*args, "--backend", "exact")
    rc2, out2, err2 = run(*args)  # the default: compiled
    ok = rc1 == 0 and rc2 == 0
    if ok:
        v1, v2 = [float(r[1]) for r in csv(out1)[1]], [float(r[1]) for r in csv(out2)[1]]
        ok = max(abs(x - y) for x, y in zip(v1, v2)) <= 1e-12 * max(abs(x) for x in v1) and \
            all(sig_digits(r[1]) == 17 for r in csv(out2)[1] if float(r[1]) != 0)
    check(f"compiled {field} equals exact", ok, out1 + err1 + out2 + err2)
rc, out, err = run("eval", fr, "--set", "a=12.4", "--set", "astar=10.8", "--set", "f=0.5", "--field", "stress",
                   "--at=0:-3,5:-1", "--plane", "strain")
head, rows = csv(out)
check("stress", rc == 0 and head == ["x", "z", "sigma_x", "sigma_z", "tau_xz", "von_mises"] and float(rows[0][5]) > 0,
      out + err)
rc, out, err = run("eval", fr, "--set", "a=12.4", "--field", "traction", "--at", "0")
check("traction needs astar", rc == 2 and "needs astar: --set astar=VALUE" in err, err)
rc, out, err = run("eval", fr, "--set", "a=12.4", "--set", "astar=13", "--set", "f=0.5", "--field", "traction",
                   "--at", "0")
check("astar > a", rc == 2 and "0 <= astar <= a" in err, err)

# centred and tilted profiles whose punch continues beyond the contact (once refused: the
# separation check took a polynomial's gap as 0 beyond the edges)
for alpha in ["1", "2", "3", "4"]:
    rc, out, err = run("check", prof("sympower.prof"), "--set", "alpha=" + alpha, "--at", "1,2,3")
    check(f"sympower alpha = {alpha} admissible", rc == 0 and out.count("admissible") == 3, out + err)
with tempfile.TemporaryDirectory() as tmp:
    tilted = os.path.join(tmp, "tilted.prof")
    with open(tilted, "w") as f:
        f.write("param A = 0.3\nparam R = 2\nedges smooth smooth\ngap = hertz(R) + power(1, -a/(2*R))\n")
    rc, out, err = run("eval", tilted, "--set", "a=3", "--field", "pressure", "--at", "1.5", "--backend", "exact")
    want = 3 / (2 * 0.3 * 2)  # centred Hertz: p(centre) = l / (A R) with half-width l = a/2
    check("centred Hertz by a tilt: evaluates", rc == 0 and abs(float(csv(out)[1][0][1]) / want - 1) < 1e-15, out + err)

# check: admissibility with where it fails
rc, out, err = run("check", fr, "--at", "10.8,12.4")
check("check ok", rc == 0 and out.count("admissible") == 2, out + err)
rc, out, err = run("check", prof("rounded.prof"), "--set", "R=-1", "--at", "2")
check("check non-physical", rc == 4 and "R must be > 0" in err, err)

# scenes
with tempfile.TemporaryDirectory() as tmp:
    def scene(text, name="s.scene"):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path
    base = f"""profile = "{fr}"
[material]
E = 1000
nu = 0.4999
rigid_punch = true
friction = 0.5
"""
    s = scene(base + """[[normal]]
force = 49.9061136779996
[[output]]
field = "pressure"
steps = [1]
line = [-7, 7, 15]
""")
    out_dir = os.path.join(tmp, "p.out")
    rc, out, err = run("run", s, "-o", out_dir)
    check("pressure-only scene", rc == 0, out + err)
    import json
    man = json.load(open(os.path.join(out_dir, "manifest.json")))
    check("P(a) = P solved", abs(float(man["steps"][0]["a"]) - 12.4) < 1e-10, str(man["steps"]))
    check("pressure-only scene derives no potential",
          "pressure" in man["derived_fields"] and "potential" not in man["derived_fields"]
          and "dpotential" not in man["derived_fields"], str(man["derived_fields"]))
    check("the manifest lists the fields", man["fields"] == ["pressure"], str(man))
    check("no coupling warning at beta = 2e-4 (nu = 0.4999)", "Dundurs" not in err and not man["warnings"], err)
    rc, out, err = run("run", scene(base.replace("nu = 0.4999", "nu = 0.3") + """[[normal]]
contact = 12.4
[[output]]
field = "ux"
steps = [1]
x = [-30, 30]
xref = 30
""", "coupled.scene"), "-o", os.path.join(tmp, "coupled.out"))
    man = json.load(open(os.path.join(tmp, "coupled.out", "manifest.json"))) if rc == 0 else {"warnings": []}
    check("coupling warning at beta = 0.29 (nu = 0.3)",
          rc == 0 and "Dundurs' beta = 2.86e-01" in err and man["warnings"], err)
    # ux under the normal load alone: (1 - 2 nu)(1 + nu) P / (2 E) each side, of opposite signs
    P = float(man["steps"][0]["P"]) if rc == 0 else 0
    rows = open(os.path.join(tmp, "coupled.out", "ux_step1.csv")).read().splitlines()[1:] if rc == 0 else []
    check("ux at a normal step: the classical coupling", rc == 0 and
          abs(float(rows[0].split(",")[1]) / (2 * 0.4 * 1.3 * P / 2000) - 1) < 1e-13, str(rows))
    rows = open(os.path.join(out_dir, "pressure_step1.csv")).read().splitlines()
    check("scene csv", rows[0] == "x,pressure" and len(rows) == 16, str(rows[:3]))

    s = scene(base + """[[normal]]
contact = 12.4
[[tangential]]
force = 11.699337709984590812
[[output]]
field = "traction"
steps = [2]
x = [0, 3]
""")
    rc, out, err = run("run", s, "-o", os.path.join(tmp, "t.out"))
    man = json.load(open(os.path.join(tmp, "t.out", "manifest.json"))) if rc == 0 else {}
    check("Q solved for a*", rc == 0 and abs(float(man["steps"][1]["astar"]) - 11.6) < 1e-9, out + err)

    # the compiled backend in a scene: same numbers as exact to 1e-12, grids spread over the cores
    grid = """[[normal]]
contact = 12.4
[[tangential]]
stick = 10.8
[[output]]
field = "stress"
steps = [2]
grid = { x = [-8, 8, 5], z = [-6, -0.5, 4] }
[[output]]
field = "traction"
steps = [2]
x = [-6, 0, 4]
"""
    rc1, o1, e1 = run("run", scene('backend = "exact"\n' + base + grid, "e.scene"), "-o", os.path.join(tmp, "e.out"))
    for backend in ["compiled", "quadrature"]:
        out_dir = os.path.join(tmp, backend + ".out")
        rc2, o2, e2 = run("run", scene(f'backend = "{backend}"\n' + base + grid, backend + ".scene"), "-o", out_dir)
        ok = rc1 == 0 and rc2 == 0
        if ok:
            for f in ["stress_step2.csv", "traction_step2.csv"]:
                ra = open(os.path.join(tmp, "e.out", f)).read().splitlines()[1:]
                rb = open(os.path.join(out_dir, f)).read().splitlines()[1:]
                for la, lb in zip(ra, rb):
                    for x, y in zip(la.split(","), lb.split(",")):
                        ok = ok and abs(float(x) - float(y)) <= 1e-12 * max(1.0, abs(float(x)))
            man = json.load(open(os.path.join(out_dir, "manifest.json")))
            ok = ok and man["backend"] == backend and all(o["backend"] == backend for o in man["outputs"])
        check(f"scene on the {backend} backend", ok, o1 + e1 + o2 + e2)
    # what the job needs, whatever the kernel cache holds: a fresh cache and a filled one
    listed = []
    for run_number in range(2):
        env = dict(os.environ, PUNCHLINE_CACHE=os.path.join(tmp, "fresh-cache"))
        out_dir = os.path.join(tmp, "d.out")
        p = subprocess.run([exe, "run", scene('backend = "compiled"\n' + base.replace(fr, prof("rounded.prof").replace(
            "rounded", "rounded_wedge")) + grid.replace("12.4", "2").replace("10.8", "1.5").replace("-8, 8", "-3, 3"),
            "d.scene"), "-o", out_dir], capture_output=True, text=True, env=env)
        man = json.load(open(os.path.join(out_dir, "manifest.json"))) if p.returncode == 0 else {}
        listed.append((man.get("derived_fields"), man.get("fields")))
        check(f"manifest, run {run_number}", p.returncode == 0, p.stdout + p.stderr)
    check("derived_fields do not depend on the kernel cache", listed[0] == listed[1] and listed[0][0], str(listed))
    check("derived_fields name the potentials for stress", all(k in (listed[0][0] or []) for k in
                                                               ["potential", "dpotential"]), str(listed))
    check("fields name the outputs", listed[0][1] == ["stress", "traction"], str(listed))

    # tangential steps by force on a 'solve' profile: a* within the widths the contact grew through
    asym = scene(base.replace(fr, prof("flat_rounded_asym.prof")) +
                 "[[normal]]\nforce = 30\n[[tangential]]\nforce = 10\n[[tangential]]\nforce = 14.99\n"
                 "[[output]]\nfield = \"traction\"\nsteps = [3]\nx = [-5, 0, 5]\n",
                 "asym.scene")
    rc, out, err = run("run", asym, "-o", os.path.join(tmp, "asym.out"))
    man = json.load(open(os.path.join(tmp, "asym.out", "manifest.json"))) if rc == 0 else {"steps": []}
    st = man["steps"]
    ok = rc == 0 and len(st) == 3 and abs(float(st[1]["Q"]) - 10) < 1e-12 and abs(float(st[2]["Q"]) - 14.99) < 1e-12
    ok = ok and all(10 < float(x["astar"]) < float(x["a"]) for x in st[1:])
    check("'solve' profile, tangential steps by force", ok, out + err)
    check("the manifest gives the contact's edges and the unknown",
          ok and all("x_left" in x and "x_right" in x and "b1" in x["unknown"] for x in st) and
          abs(float(st[0]["x_right"]) - float(st[0]["x_left"]) - float(st[0]["a"])) < 1e-12 and
          "stick_x_left" in st[1], str(st))
    rc, out, err = run("run", scene(base.replace(fr, prof("flat_rounded_asym.prof")) + "[[normal]]\nforce = 30\n"
                                    "[[tangential]]\nforce = 15.5\n", "slide.scene"),
                       "-o", os.path.join(tmp, "slide.out"))
    check("Q = f P: the punch slides", rc == 4 and "the punch slides" in err, err)

    s = scene(base + "[[normal]]\ncontact = 12.4\n[[output]]\nfield = \"traction\"\nsteps = [1]\nx = [0]\n")
    rc, out, err = run("run", s, "-o", os.path.join(tmp, "bad.out"))
    check("traction needs a tangential step", rc == 3 and
          re.match(r".*s\.scene:\d+:\d+: 'traction' needs a \[\[tangential\]\] step", err.strip()), err)
    # scene values and keys: every key not in the schema, every bad value, with its line and column
    good = base + "[[normal]]\ncontact = 12.4\n[[output]]\nfield = \"pressure\"\nsteps = [1]\nx = [0]\n"
    finite = r"s\.scene:8:9: 'force' must be a finite number"
    for what, text, says in [
            ("force = nan", good.replace("contact = 12.4", "force = nan"), finite),
            ("force = inf", good.replace("contact = 12.4", "force = inf"), finite),
            ("force = 0", good.replace("contact = 12.4", "force = 0"), r"s\.scene:8:9: 'force' must be > 0"),
            ("force = -5", good.replace("contact = 12.4", "force = -5"), r"s\.scene:8:9: 'force' must be > 0"),
            ("contact = 0", good.replace("contact = 12.4", "contact = 0"), r"s\.scene:8:11: 'contact' must be > 0"),
            ("frictoin", good.replace("friction =", "frictoin ="),
             r"s\.scene:6:1: unknown key 'frictoin' in \[material\] \(did you mean 'friction'\?\)"),
            ("digts", "digts = 3\n" + good,
             r"s\.scene:1:1: unknown key 'digts' in the scene \(did you mean 'digits'\?\)"),
            ("contcat", good.replace("contact =", "contcat ="), r"s\.scene:8:1: unknown key 'contcat' .*'contact'"),
            ("Poisson", good.replace("nu =", "Poisson ="), r"s\.scene:4:1: unknown key 'Poisson' in \[material\]"),
            ("xref on a traction", good.replace("x = [0]", "x = [0]\nxref = 3"),
             r"s\.scene:13:8: 'xref' .* 'pressure'"),
            ("no step 3", good.replace("steps = [1]", "steps = [3]"), r"s\.scene:11:10: no step 3 in the load history"),
            ("a grid too large", good.replace('field = "pressure"', 'field = "stress"').replace(
                "x = [0]", "grid = { x = [-1, 1, 100000], z = [-2, -1, 100000] }"), r"s\.scene:9:1: an output of "
                                                                                     r"10000000000 points: at most")]:
        rc, out, err = run("run", scene(text), "-o", os.path.join(tmp, "bad.out"))
        check("scene refused: " + what, rc == 3 and re.search(says, err.strip()) and
              not os.path.exists(os.path.join(tmp, "bad.out")), err)

    s = scene(base + "[[normal]]\ncontact = 12.4\nfoo = = 3\n")
    rc, out, err = run("run", s, "-o", os.path.join(tmp, "bad.out"))
    check("toml syntax error", rc == 3 and re.match(r".*s\.scene:9:\d+: ", err.strip()), err)
    # a failing step: nothing is left behind
    s = scene(base.replace("nu = 0.4999", "nu = 0.4999\n") + "[[normal]]\ncontact = 12.4\n[[normal]]\ncontact = 8\n"
              "[[output]]\nfield = \"pressure\"\nsteps = [1]\nx = [0]\n")
    rc, out, err = run("run", s, "-o", os.path.join(tmp, "fail.out"))
    left = [n for n in os.listdir(tmp) if n.startswith("fail.out")]
    check("failed run leaves nothing", rc == 4 and left == [], err + str(left))

# --version, and every command's --help ends with an example that names a shipped file
rc, out, err = run("--version")
check("--version", rc == 0 and re.match(r"punchline \d+\.\d+\.\d+ \(punchline-kernels-\d+\)$", out.strip()) is not None,
      out + err)
for command in ("derive", "eval", "check", "run", "export", "plot"):
    rc, out, err = run(command, "--help")
    last = out.rstrip().splitlines()[-2:]
    check(command + " --help ends with an example", rc == 0 and len(last) == 2 and last[0] == "Example:" and
          last[1].strip().startswith("punchline " + command + " profiles/") and
          os.path.exists(os.path.join(src, last[1].split()[2])), out)

# the built-in kernels' lanes: the baseline (SSE2) and, on a processor with AVX2 or AVX-512, the
# modules compiled for them give the same pressures to rounding (PUNCHLINE_ISA limits the set)
xs = ",".join("%.6f" % (-6.2 + 12.4 * (i + 0.5) / 61) for i in range(61))
lanes = {}
for isa in ("baseline", "avx2", "best"):
    env = dict(os.environ, PUNCHLINE_ISA=isa)
    p = subprocess.run([exe, "eval", prof("flat_rounded.prof"), "--set", "a=12.4", "--field", "pressure",
                        "--backend", "compiled", "--at=" + xs], capture_output=True, text=True, timeout=600, env=env)
    lanes[isa] = [float(r[1]) for r in csv(p.stdout)[1]] if p.returncode == 0 else []
    check("compiled pressure, ISA " + isa, p.returncode == 0 and len(lanes[isa]) == 61 and not p.stderr, p.stderr)
scale = max(map(abs, lanes["baseline"]), default=1)
for isa in ("avx2", "best"):
    check("baseline and " + isa + " lanes agree", len(lanes[isa]) == len(lanes["baseline"]) and
          all(abs(u - v) <= 64 * 2.2e-16 * scale for u, v in zip(lanes[isa], lanes["baseline"])), str(lanes))

report()
