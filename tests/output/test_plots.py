#!/usr/bin/env python3
"""Scenes' [[plot]] entries and `punchline plot`: each figure is a PNG of the stated size with its curves or its map
drawn, its gnuplot script and data beside it (the script redraws it), and the manifest lists them;
without gnuplot, or when it fails, the run warns once and writes the data and scripts anyway; bad
[[plot]] entries are scene errors with their line and column.

Run by meson: test_plots.py PUNCHLINE_EXE SOURCE_DIR (Python with PIL: Debian python3-pil).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from PIL import Image

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
profile = os.path.join(src, "profiles", "flat_rounded.prof")
# gnuplot's default line colours, in order (curve 1, 2, 3)
LINE_COLOURS = [(0x94, 0x00, 0xd3), (0x00, 0x9e, 0x73), (0x56, 0xb4, 0xe9)]


def run(*args, env=None):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600, env=env)
    return p.returncode, p.stdout, p.stderr


def scene(tmp, plots, name="s.scene"):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(f'profile = "{profile}"\n[material]\nE = 1000\nnu = 0.4999\nrigid_punch = true\nfriction = 0.5\n'
                "[[normal]]\ncontact = 11.6\n[[normal]]\ncontact = 12.4\n[[tangential]]\nstick = 10.8\n" + plots)
    return path


def near(c, want, tol=40):
    return all(abs(a - b) <= tol for a, b in zip(c[:3], want))


def pixels(png):
    image = Image.open(png).convert("RGB")
    w, h = image.size
    # inside the frame only (margins hold the title, labels and key)
    inner = [image.getpixel((x, y)) for x in range(w // 8, w - w // 8, 2) for y in range(h // 8, h - h // 6, 2)]
    return image.size, inner


PLOTS = """
[[plot]]
field = "pressure"
steps = [1, 2]
line = [-7, 7, 141]
title = "pressure"
xlabel = "x (mm)"
size = [700, 420]
[[plot]]
name = "q"
field = "traction"
steps = [3]
x = [-6, -3, 0, 3, 6]
[[plot]]
field = "stress"
steps = [2, 3]
grid = { x = [-10, 10, 41], z = [-8, -0.1, 20] }
component = "sigma_z"
"""

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out")
    rc, stdout, err = run("run", scene(tmp, PLOTS), "-o", out)
    check("a scene with plots runs", rc == 0 and "warning" not in err, err)
    man = json.load(open(os.path.join(out, "manifest.json"))) if rc == 0 else {"figures": [], "files": []}
    names = [f["name"] for f in man["figures"]]
    check("figures: one per curve plot, one map per step", names ==
          ["plot_pressure", "q", "plot_stress_step2", "plot_stress_step3"], str(names))
    check("the manifest lists every file in the folder", sorted(man["files"]) == sorted(os.listdir(out)),
          f"{sorted(man['files'])} vs {sorted(os.listdir(out)) if os.path.isdir(out) else None}")
    for fig in man["figures"]:
        png = os.path.join(out, fig["png"] or "")
        ok = fig["png"] is not None and os.path.exists(png)
        check(f"{fig['name']}: PNG drawn", ok, str(fig))
        if not ok:
            continue
        with open(png, "rb") as f:
            check(f"{fig['name']}: a PNG file", f.read(8) == b"\x89PNG\r\n\x1a\n")
        size, inner = pixels(png)
        script = open(os.path.join(out, fig["script"])).read()
        check(f"{fig['name']}: its script draws it", f'set output "./{fig["png"]}"' in script and
              all(d in script for d in fig["data"] if d.endswith(".dat") or fig["field"] != "stress"), script)
        check(f"{fig['name']}: data files exist", all(os.path.exists(os.path.join(out, d)) for d in fig["data"]))
        if fig["field"] == "stress":
            colours = {p for p in inner}
            check(f"{fig['name']}: a filled map (many colours)", len(colours) > 200, str(len(colours)))
            check(f"{fig['name']}: the height follows the grid (equal axes)", size[0] == 900 and size[1] < 560,
                  str(size))
        else:
            curves = len(fig["data"])
            for k in range(curves):
                drawn = sum(near(p, LINE_COLOURS[k]) for p in inner)
                check(f"{fig['name']}: curve {k + 1} drawn", drawn > 20, str(drawn))
            if fig["name"] == "plot_pressure":
                check("size = [700, 420]", size == (700, 420), str(size))
    # the data are the outputs' own: the map's rows of constant z, a blank line between them
    dat = open(os.path.join(out, "plot_stress_step2.dat")).read().split("\n\n")
    check("grid data: 20 rows of 41 points", len([b for b in dat if b.strip()]) == 20 and
          all(len(b.strip().split("\n")) == 41 for b in dat if b.strip()), str(len(dat)))
    csv = open(os.path.join(out, "plot_stress_step2.csv")).read().split("\n")
    first = csv[1].split(",")
    check("grid data: x, z and sigma_z of the CSV", dat[0].split("\n")[0] == f"{first[0]} {first[1]} {first[3]}",
          dat[0].split("\n")[0] + " vs " + csv[1])
    # the script redraws the figure where it lies
    os.remove(os.path.join(out, "q.png"))
    p = subprocess.run(["gnuplot", "q.gp"], cwd=out, capture_output=True, text=True)
    check("gnuplot q.gp redraws q.png", p.returncode == 0 and os.path.exists(os.path.join(out, "q.png")), p.stderr)

    # no gnuplot, and a gnuplot that fails: one warning, the data and scripts written, no PNG
    for what, program, says in [("missing", "/nonexistent/gnuplot", "cannot run '/nonexistent/gnuplot'"),
                                ("failing", shutil.which("false") or "/bin/false", "failed on")]:
        env = dict(os.environ, PUNCHLINE_GNUPLOT=program)
        out2 = os.path.join(tmp, what)
        rc, stdout, err = run("run", scene(tmp, PLOTS), "-o", out2, env=env)
        man = json.load(open(os.path.join(out2, "manifest.json"))) if rc == 0 else {"figures": [{}]}
        check(f"gnuplot {what}: the run succeeds, warning once", rc == 0 and err.count("figures not drawn") == 1 and
              says in err, err)
        check(f"gnuplot {what}: scripts and data, no PNG",
              all(f.get("png", 0) is None and os.path.exists(os.path.join(out2, f["script"])) for f in man["figures"])
              and not any(n.endswith(".png") for n in os.listdir(out2)), str(man["figures"]))

    # bad entries: the scene's line and column
    for what, plot, says in [
            ("component of a pressure", 'field = "pressure"\nsteps = [1]\nx = [0]\ncomponent = "sigma_x"',
             ":17:13: 'component' applies to 'stress' only"),
            ("unknown component", 'field = "stress"\nsteps = [1]\ngrid = { x = [0, 1, 2], z = [-2, -1, 2] }\n'
             'component = "sigma_y"', ":17:13: 'component' must be sigma_x"),
            ("a path as name", 'name = "../x"\nfield = "pressure"\nsteps = [1]\nx = [0]',
             ":14:8: 'name' must be a plain file name"),
            ("a field's name", 'name = "pressure"\nfield = "pressure"\nsteps = [1]\nx = [0]',
             ":14:8: 'name' must not be a field's name"),
            ("an output's file name", 'name = "ux_3"\nfield = "pressure"\nsteps = [1]\nx = [0]',
             ":14:8: 'name' must not be a field's name (or FIELD_K)"),
            ("size", 'field = "pressure"\nsteps = [1]\nx = [0]\nsize = [50, 400]', ":17:9: 'size': pixels must be"),
            ("misspelt key", 'field = "pressure"\nsteps = [1]\nx = [0]\ntitel = "p"',
             ":17:1: unknown key 'titel' in [[plot]] (did you mean 'title'?)")]:
        rc, stdout, err = run("run", scene(tmp, "[[plot]]\n" + plot + "\n", "bad.scene"), "-o",
                              os.path.join(tmp, "bad.out"))
        check(f"bad [[plot]]: {what}", rc == 3 and "bad.scene" + says in err, err)
    rc, stdout, err = run("run", scene(tmp, '[[plot]]\nname = "a"\nfield = "pressure"\nsteps = [1]\nx = [0]\n' * 2,
                                       "twice.scene"), "-o", os.path.join(tmp, "twice.out"))
    check("two plots of one name", rc == 3 and "twice.scene:19:8: another [[plot]] is named 'a'" in err, err)

# Text from a scene, a command line or a file name is data to gnuplot, never code: every text that
# the scripts hold, tried with each construct gnuplot interprets (backquotes run a shell command in
# double quotes and bare text; system(), @macros, ';' and '!' act outside strings; a line break would
# end the string; a quote could close it; a pipe or '<' as a file name is a command). Each attack
# would touch a canary file; none may exist after, and gnuplot must read each text back as it was.
HOSTILE = [
    "Fig `touch {c}/backquote` done",
    "a ' . system('touch {c}/quote') . ' b",
    'a " . system("touch {c}/dquote") . " b',
    "line one\nsystem('touch {c}/newline')\n! touch {c}/bang",
    "m = \"system('touch {c}/macro')\"; set title @m",
    "tab\there, cr\rthere, bell\x07 and backslash at the end \\",
    "'' ; `touch {c}/doubled` ''",
]


def literals_read_back(script, prefixes):
    """Each line of `script` that starts with one of `prefixes`, its string printed by gnuplot itself."""
    lines = [ln for ln in script.split("\n") if ln.startswith(prefixes)]
    program = "\n".join("print " + ln.split(" ", 2)[2] for ln in lines) + "\n"
    p = subprocess.run(["gnuplot"], input=program, capture_output=True, text=True, timeout=60)
    return p.stderr.split("\n")[:len(lines)]  # gnuplot prints to stderr


def flat(text):
    return "".join(" " if ord(ch) < 0x20 or ord(ch) == 0x7f else ch for ch in text)


def toml_string(text):
    return json.dumps(text)  # a JSON string is a TOML basic string for these characters


with tempfile.TemporaryDirectory() as tmp:
    canary = os.path.join(tmp, "canary")
    os.mkdir(canary)
    texts = [h.format(c=canary) for h in HOSTILE]
    plots = ""
    for k, t in enumerate(texts):
        plots += (f'[[plot]]\nname = "h{k}"\nfield = "pressure"\nsteps = [2]\nx = [-6, 0, 6]\n'
                  f"title = {toml_string(t)}\nxlabel = {toml_string(t[::-1])}\nylabel = {toml_string(t + 'y')}\n")
    out = os.path.join(tmp, "out")
    rc, stdout, err = run("run", scene(tmp, plots), "-o", out)
    check("hostile titles: the scene runs, every figure drawn", rc == 0 and all(
        os.path.exists(os.path.join(out, f"h{k}.png")) for k in range(len(texts))), err)
    for k, t in enumerate(texts):
        script = open(os.path.join(out, f"h{k}.gp")).read() if rc == 0 else ""
        back = literals_read_back(script, ("set title ", "set xlabel ", "set ylabel "))
        check(f"hostile title {k}: gnuplot reads title and labels back verbatim",
              back == [flat(t), flat(t[::-1]), flat(t + "y")], repr(back))
    for k, t in enumerate(texts):
        rc, stdout, err = run("plot", profile, "--field", "pressure", "--set", "a=12.4", "--at=-6:6:5",
                              "--title", t, "--xlabel", t, "--ylabel", t, "-o", os.path.join(tmp, f"p{k}"))
        check(f"plot --title hostile {k}: drawn", rc == 0 and os.path.exists(os.path.join(tmp, f"p{k}",
                                                                                        "pressure.png")), err)
    # file names that reach titles: a scene's (sweep) and a profile's (plot); and a plot's own name
    odd = os.path.join(tmp, "q`touch odd_bq`$(touch odd_dollar)'.x")
    os.mkdir(odd)
    prof = os.path.join(odd, "p`touch prof_bq`'q.prof")
    shutil.copy(profile, prof)
    rc, stdout, err = subprocess.run([exe, "plot", prof, "--field", "pressure", "--vary", "a=11.6,12.4",
                                      "--at=-6:6:5", "-o", "fig"], cwd=odd, capture_output=True, text=True,
                                     timeout=600).returncode, "", ""
    check("plot of a profile with backquotes in its name: drawn", rc == 0 and os.path.exists(
        os.path.join(odd, "fig", "pressure.png")))
    sc = os.path.join(odd, "s`touch scene_bq`'.scene")
    shutil.copy(os.path.join(src, "profiles", "jaeger2002_fem.scene"), sc)
    with open(sc) as f:
        text = f.read().replace('profile = "flat_rounded.prof"', f"profile = {toml_string(profile)}")
    with open(sc, "w") as f:
        f.write(text)
    p = subprocess.run([exe, "sweep", sc, "--vary", "R=60,80", "--report", "force", "-o", "study.csv"], cwd=odd,
                       capture_output=True, text=True, timeout=600)
    figs = os.path.join(odd, "study.figures")
    check("sweep of a scene with backquotes in its name: figures drawn", p.returncode == 0 and os.path.isdir(figs)
          and any(n.endswith(".png") for n in os.listdir(figs)), p.stderr)
    if p.returncode == 0:
        script = open(os.path.join(figs, sorted(n for n in os.listdir(figs) if n.endswith(".gp"))[0])).read()
        back = literals_read_back(script, ("set title ",))
        check("sweep: the scene's file name read back verbatim in the title",
              len(back) == 1 and back[0].endswith(os.path.basename(sc)), repr(back))
    # gnuplot runs in the figures' folders: a command from a file name would touch its file there
    made = [n for d in [os.getcwd()] + [w[0] for w in os.walk(tmp)] for n in os.listdir(d)]
    ran = sorted(os.listdir(canary)) + sorted(n for n in made if n.startswith(("odd_", "prof_", "scene_")))
    check("no text of a scene, an option or a file name ran as a command", ran == [], str(ran))

# the main job draws the paper's figures
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "fem.out")
    rc, stdout, err = run("run", os.path.join(src, "profiles", "jaeger2002_fem.scene"), "-o", out)
    man = json.load(open(os.path.join(out, "manifest.json"))) if rc == 0 else {"figures": []}
    pngs = [f["png"] for f in man["figures"]]
    check("the main job draws Figs. 6, 7, 9 and 10", rc == 0 and pngs == [
        "fig6_pressure.png", "fig7_traction.png", "fig9_von_mises.png", "fig10_ux.png"] and
        all(os.path.exists(os.path.join(out, p)) for p in pngs), err + str(pngs))

# punchline plot: a quick figure of one field, its data, script and manifest in a folder
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "p")
    rc, stdout, err = run("plot", profile, "--field", "pressure", "--vary", "a=10.8,11.6,12.4", "--at=-7:7:141",
                          "-o", out)
    listed = json.load(open(os.path.join(out, "manifest.json")))["files"] if rc == 0 else []
    check("plot: curves over --vary", rc == 0 and sorted(listed) == sorted(os.listdir(out)) == sorted(
        ["pressure_1.csv", "pressure_2.csv", "pressure_3.csv", "pressure.gp", "pressure.png", "manifest.json"]),
          err + str(listed))
    if rc == 0:
        size, inner = pixels(os.path.join(out, "pressure.png"))
        check("plot: 900 x 560", size == (900, 560), str(size))
        for k in range(3):
            drawn = sum(near(p, LINE_COLOURS[k]) for p in inner)
            check(f"plot: curve {k + 1} drawn", drawn > 20, str(drawn))
        first = open(os.path.join(out, "pressure_3.csv")).read()
        rc2, same, err2 = run("eval", profile, "--set", "a=12.4", "--field", "pressure", "--at=-7:7:141")
        check("plot: its data is eval's", rc2 == 0 and first == same, err2)
    rc, stdout, err = run("plot", profile, "--field", "pressure", "--set", "a=12.4", "--at=-7:7:41", "-o", out)
    check("plot: replaces its own folder", rc == 0 and "pressure.csv" in os.listdir(out), err)
    mine = os.path.join(tmp, "mine")
    os.mkdir(mine)
    open(os.path.join(mine, "notes.txt"), "w").write("mine")
    rc, stdout, err = run("plot", profile, "--field", "pressure", "--set", "a=12.4", "--at=-7:7:41", "-o", mine)
    check("plot: refuses a folder it did not write", rc == 2 and os.listdir(mine) == ["notes.txt"], err)
    rc, stdout, err = run("plot", profile, "--field", "stress", "--set", "a=12.4", "--set", "astar=10.8", "--set",
                          "f=0.5", "--component", "tau_xz", "--at=-10:10:41,-6:-0.1:20", "-o", os.path.join(tmp, "m"))
    if rc == 0:
        size, inner = pixels(os.path.join(tmp, "m", "stress.png"))
        check("plot: a map", len(set(inner)) > 200 and size[1] < 560, f"{size} {len(set(inner))}")
    else:
        check("plot: a map", False, err)
    for args, says in [(["--field", "pressure", "--component", "x", "--at", "0:1:3"], "--component applies to"),
                       (["--field", "stress", "--at=1:-1"], "a map needs --at X1:X2:NX,Z1:Z2:NZ"),
                       (["--field", "stress", "--at=0:1:3,-2:-1:2", "--component", "sxx"], "is not a column of"),
                       (["--field", "pressure", "--vary", "a", "--at", "0:1:3"], "--vary must be NAME=V1,V2"),
                       (["--field", "pressure", "--size", "50,50", "--at", "0:1:3"], "--size must be")]:
        rc, stdout, err = run("plot", profile, "--set", "a=12.4", *args, "-o", os.path.join(tmp, "bad"))
        check(f"plot {' '.join(args)}: usage error", rc == 2 and says in err and not os.path.exists(
            os.path.join(tmp, "bad")), err)
report()
