#!/usr/bin/env python3
"""A scene's grid outputs as VTK XML (and the K-th output of a field in files FIELD_K_stepN): each
step's .vtr read back by VTK's own reader (Debian python3-vtk9) holds the CSV's coordinates and
every value of every component, and the .pvd names every step's file, in load order.

Run by meson: test_vtk.py PUNCHLINE_EXE SOURCE_DIR.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
profile = os.path.join(src, "profiles", "flat_rounded.prof")


def same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


def compare(folder, record):
    rows = list(csv.reader(open(os.path.join(folder, record["file"]))))
    header, rows = rows[0], rows[1:]
    reader = vtk.vtkXMLRectilinearGridReader()
    reader.SetFileName(os.path.join(folder, record["vtk"]))
    reader.Update()
    grid = reader.GetOutput()
    nx, nz = record["grid"]["nx"], record["grid"]["nz"]
    name = f"{record['file']} as {record['vtk']}"
    check(f"{name}: dimensions", grid.GetDimensions() == (nx, nz, 1), str(grid.GetDimensions()))
    x = vtk_to_numpy(grid.GetXCoordinates())
    z = vtk_to_numpy(grid.GetYCoordinates())
    check(f"{name}: x coordinates", [float(r[0]) for r in rows[:nx]] == list(x))
    check(f"{name}: z coordinates", [float(rows[j * nx][1]) for j in range(nz)] == list(z))
    data = grid.GetPointData()
    check(f"{name}: one array per component", [data.GetArrayName(k) for k in range(data.GetNumberOfArrays())] ==
          header[2:], str(header))
    for k, column in enumerate(header[2:], start=2):
        got = vtk_to_numpy(data.GetArray(column))
        bad = [i for i, r in enumerate(rows) if not same(float(r[k]), float(got[i]))]
        check(f"{name}: every {column} equals the CSV's", len(got) == len(rows) and not bad, str(bad[:5]))
        # VTK's point order is x fastest: its point i is the CSV's row i
        i = len(rows) // 3
        px = grid.GetPoint(i)
        check(f"{name}: point {i} is the CSV's row {i}", (px[0], px[1]) == (float(rows[i][0]), float(rows[i][1])))


SCENE = f'''profile = "{profile}"
BACKEND
[material]
E = 1000
nu = 0.4999
rigid_punch = true
friction = 0.5
[[normal]]
contact = 11.6
[[normal]]
contact = 12.4
[[tangential]]
stick = 10.8
[[output]]
field = "stress"
steps = [1, 3, 2]
grid = {{ x = [-10, 10, 9], z = [-8, -0.5, 4] }}
[[output]]
field = "stress"
steps = [3]
grid = {{ x = [-6.2, 6.2, 5], z = [-1, -0.001, 3] }}
[[output]]
field = "pressure"
steps = [1]
x = [0]
'''

for backend in ['backend = "compiled"', 'backend = "exact"\ndigits = 22']:
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "g.scene")
        open(path, "w").write(SCENE.replace("BACKEND", backend))
        out = os.path.join(tmp, "g.out")
        p = subprocess.run([exe, "run", path, "-o", out], capture_output=True, text=True, timeout=900)
        check(f"{backend}: the scene runs", p.returncode == 0, p.stderr)
        if p.returncode != 0:
            continue
        man = json.load(open(os.path.join(out, "manifest.json")))
        grids = [r for r in man["outputs"] if r["field"] == "stress"]
        check(f"{backend}: each grid output has its .vtr", len(grids) == 4 and all("vtk" in r for r in grids) and
              not any("vtk" in r for r in man["outputs"] if r["field"] == "pressure"), str(man["outputs"]))
        check(f"{backend}: the manifest lists the VTK files", all(r["vtk"] in man["files"] for r in grids) and
              "stress.pvd" in man["files"] and "stress_2.pvd" in man["files"], str(man["files"]))
        for r in grids:
            compare(out, r)
        for pvd, steps in [("stress.pvd", [1, 3, 2]), ("stress_2.pvd", [3])]:
            sets = ET.parse(os.path.join(out, pvd)).getroot().find("Collection").findall("DataSet")
            check(f"{backend}: {pvd} names every step", [int(d.get("timestep")) for d in sets] == steps and
                  [d.get("file") for d in sets] == [pvd[:-4] + f"_step{n}.vtr" for n in steps], pvd)
report()
