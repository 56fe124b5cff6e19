#!/usr/bin/env python3
"""Exported code against the engine: `punchline export --to cpp` (a header compiled into a small
driver) and `--to python` (a module imported here) evaluated at the extremes and at random points,
compared with the exact back end at 20 digits (`punchline eval`); and `--to latex --standalone`
compiled with pdflatex for every shipped profile.

Run by meson: test_export_code.py PUNCHLINE_EXE SOURCE_DIR. Needs NumPy and scipy (the module's
own dependencies) and a C++ compiler ($PUNCHLINE_CXX or c++). Prints 'N passed, N failed'.

Bounds (stated as the compiled kernels' test states them, tests/codegen/test_compiled.cpp):
- C++ header: 1e-12 of the field's scale everywhere, down to 1e-11 a from the edges and for a
  contact just past where its growth starts: the header holds the kernels of `--backend compiled`
  and its growth routes where the closed forms cancel. A 'solve' profile has no growth route: 1e-12
  plus the conditioning of a point near an edge whose position comes from the unknown.
- Python module: the same, with the same growth routes (its 2F1 comes from scipy for real
  arguments and from mpmath for complex ones, where scipy's loses digits near |z| = 1).
"""
import importlib.util
import os
import re
import random
import shutil
import subprocess
import sys
import tempfile
from decimal import Decimal

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = sys.argv[1], os.path.abspath(sys.argv[2])
cxx = os.environ.get("PUNCHLINE_CXX") or "c++"


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        raise RuntimeError(f"punchline {' '.join(args)}: {p.stderr}")
    return p.stdout


def dec(v):
    """A double's exact decimal value: the exact back end sees the very number the exports see."""
    return format(Decimal(v))


def exact(prof, field, a, points):
    """The exact back end at 20 digits: a list of floats (or complex for potentials)."""
    at = ",".join(points)
    rows = run("eval", prof, "--field", field, "--set", f"a={dec(a)}", "--at=" + at, "--digits", "20").split("\n")[1:]
    cells = [r.split(",") for r in rows if r]
    if field in ("potential", "dpotential"):
        return [complex(float(c[2]), float(c[3])) for c in cells]
    return [float(c[-1]) for c in cells]


def exact_scalar(prof, field, values):
    rows = run("eval", prof, "--field", field, "--at=" + ",".join(dec(v) for v in values), "--digits", "20")
    return [[float(x) for x in r.split(",")[1:]] for r in rows.split("\n")[1:] if r]


DRIVER = r"""
#include <complex>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>
#include "profile.hpp"
// reads: 'pressure a x' | 'potential a x z' | 'dpotential a x z' | 'stress a astar f x z nu strain' | 'force a' |
// 'dforce s' | 'edge a' | the array forms 'pressures ..', 'potentials ..', 'stresses ..' (see below)
// | 'traction a astar f x' | 'tforce a astar f' | 'tractions ..', 'uz ..', 'ux ..' (lines, see below)
// | 'unknown a' (a 'solve' profile, -DSOLVE)
// | 'memory k w0 .. wk g0 .. gk-1' (a load history's state, for the m* lines after it: 'mtractions n x1 .. xn',
// 'mtforce', 'muz a beta xref n x1 .. xn', 'mux ..', 'mstresses a nu strain n x1 z1 .. xn zn')
int main() {
    const double* P = exported::default_parameters.data();
    std::string f;
    std::vector<double> width, g;
    auto mem = [&] { return exported::Memory{width.data(), g.data(), g.size()}; };
    auto line = [](const std::vector<double>& v) {
        for (const double u : v) std::printf("%.17g ", u);
        std::printf("\n");
    };
    auto points = [](long n) {
        std::vector<double> v(static_cast<size_t>(n));
        for (double& u : v) std::cin >> u;
        return v;
    };
    while (std::cin >> f) {
        double a, x, z;
        if (f == "memory") {
            long k;
            std::cin >> k;
            width = points(k + 1), g = points(k);
        }
        else if (f == "mtractions") {
            long n;
            std::cin >> n;
            const std::vector<double> xs = points(n);
            std::vector<double> out(xs.size());
            exported::traction(P, mem(), xs.data(), out.data(), xs.size());
            line(out);
        }
        else if (f == "mtforce") std::printf("%.17g\n", exported::tforce(P, mem()));
        else if (f == "muz" || f == "mux") {
            double beta, xref;
            long n;
            std::cin >> a >> beta >> xref >> n;
            const std::vector<double> xs = points(n);
            std::vector<double> out(xs.size());
            if (f == "muz") exported::uz(P, a, mem(), beta, xs.data(), xs.size(), xref, out.data());
            else exported::ux(P, a, mem(), beta, xs.data(), xs.size(), xref, out.data());
            line(out);
        }
        else if (f == "mstresses") {
            double nu;
            int strain;
            long n;
            std::cin >> a >> nu >> strain >> n;
            const std::vector<double> xz = points(2 * n);
            std::vector<double> xs, zs, out(4 * static_cast<size_t>(n));
            for (long k = 0; k < n; ++k) xs.push_back(xz[2 * size_t(k)]), zs.push_back(xz[2 * size_t(k) + 1]);
            exported::stress(P, a, mem(), xs.data(), zs.data(), xs.size(), nu, strain != 0, out.data());
            line(out);
        }
        if (f == "pressure") { std::cin >> a >> x; std::printf("%.17g\n", exported::pressure(P, a, x)); }
        else if (f == "pressures") {  // the array form: 'pressures a n x1 .. xn', one line of n values
            long n;
            std::cin >> a >> n;
            std::vector<double> xs(static_cast<size_t>(n)), ps(xs.size());
            for (double& v : xs) std::cin >> v;
            exported::pressure(P, a, xs.data(), ps.data(), xs.size());
            for (const double v : ps) std::printf("%.17g ", v);
            std::printf("\n");
        }
        else if (f == "potential" || f == "dpotential") {
            std::cin >> a >> x >> z;
            const std::complex<double> v =
                f == "potential" ? exported::potential(P, a, {x, z}) : exported::dpotential(P, a, {x, z});
            std::printf("%.17g %.17g\n", v.real(), v.imag());
        }
        else if (f == "stress") {  // 'stress a astar f x z nu strain': four values
            double astar, fr, nu;
            int strain;
            std::cin >> a >> astar >> fr >> x >> z >> nu >> strain;
            double o[4];
            exported::stress(P, a, astar, fr, x, z, nu, strain != 0, o);
            std::printf("%.17g %.17g %.17g %.17g\n", o[0], o[1], o[2], o[3]);
        }
        else if (f == "stresses") {  // the array form: 'stresses a astar f nu strain n x1 z1 .. xn zn', one line
            double astar, fr, nu;
            int strain;
            long n;
            std::cin >> a >> astar >> fr >> nu >> strain >> n;
            std::vector<double> xs(static_cast<size_t>(n)), zs(xs.size()), o(4 * xs.size());
            for (long k = 0; k < n; ++k) std::cin >> xs[size_t(k)] >> zs[size_t(k)];
            exported::stress(P, a, astar, fr, xs.data(), zs.data(), xs.size(), nu, strain != 0, o.data());
            for (const double v : o) std::printf("%.17g ", v);
            std::printf("\n");
        }
        else if (f == "potentials") {  // the array form: 'potentials a n x1 z1 .. xn zn': phi, phi' per point
            long n;
            std::cin >> a >> n;
            std::vector<std::complex<double>> ws(static_cast<size_t>(n)), p(ws.size()), dp(ws.size());
            for (auto& w : ws) { std::cin >> x >> z; w = {x, z}; }
            exported::potentials(P, a, ws.data(), p.data(), dp.data(), ws.size());
            for (size_t k = 0; k < ws.size(); ++k)
                std::printf("%.17g %.17g %.17g %.17g ", p[k].real(), p[k].imag(), dp[k].real(), dp[k].imag());
            std::printf("\n");
        }
        else if (f == "tractions" || f == "uz" || f == "ux") {
            // 'tractions a astar f n x1 .. xn', 'uz a astar f beta xref n x1 .. xn' (ux alike): one line
            double astar, fr, beta = 0, xref = 0;
            long n;
            std::cin >> a >> astar >> fr;
            if (f != "tractions") std::cin >> beta >> xref;
            std::cin >> n;
            std::vector<double> xs(static_cast<size_t>(n)), out(xs.size());
            for (double& v : xs) std::cin >> v;
            if (f == "tractions") exported::traction(P, a, astar, fr, xs.data(), out.data(), xs.size());
            else if (f == "uz") exported::uz(P, a, astar, fr, beta, xs.data(), xs.size(), xref, out.data());
            else exported::ux(P, a, astar, fr, beta, xs.data(), xs.size(), xref, out.data());
            for (const double v : out) std::printf("%.17g ", v);
            std::printf("\n");
        }
        else if (f == "traction") {
            double astar, fr;
            std::cin >> a >> astar >> fr >> x;
            std::printf("%.17g\n", exported::traction(P, a, astar, fr, x));
        }
        else if (f == "tforce") {
            double astar, fr;
            std::cin >> a >> astar >> fr;
            std::printf("%.17g\n", exported::tforce(P, a, astar, fr));
        }
        else if (f == "force") { std::cin >> a; std::printf("%.17g\n", exported::force(P, a)); }
        else if (f == "dforce") { std::cin >> a; std::printf("%.17g\n", exported::dforce(P, a)); }
        else if (f == "edge") {
            std::cin >> a;
            std::printf("%.17g %.17g\n", exported::edge_left(P, a), exported::edge_right(P, a));
        }
#ifdef SOLVE
        else if (f == "unknown") {
            std::cin >> a;
            try { std::printf("%.17g\n", exported::unknown(P, a)); }
            catch (const std::domain_error& e) { std::printf("domain_error %s\n", e.what()); }
        }
#endif
    }
}
"""


class CppExport:
    def __init__(self, prof, tmp):
        header = os.path.join(tmp, "profile.hpp")
        run("export", prof, "--to", "cpp", "--namespace", "exported", "-o", header)
        with open(header) as f:
            text = f.read()
        check("header has no profile identifiers", "punchline_export" not in text)
        driver = os.path.join(tmp, "driver.cpp")
        with open(driver, "w") as f:
            f.write(DRIVER)
        # the growth routes where the closed forms cancel (near smooth edges, a short growth)
        self.growth = "punchline_runtime::Growth growth(" in text
        self.exe = os.path.join(tmp, "driver")
        libs = ["-lflint-arb", "-lflint"] if "acb_hypgeom" in text else []
        solve = ["-DSOLVE"] if "inline double unknown(" in text else []
        p = subprocess.run([cxx, "-std=c++17", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror", *solve, "-I", tmp,
                            driver, "-o", self.exe, *libs], capture_output=True, text=True)
        check("exported header compiles warning-free", p.returncode == 0, p.stderr[:2000])
        # and without SIMD (the scalar forms of the runtime's lanes), as a user without xsimd builds it
        p = subprocess.run([cxx, "-std=c++17", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror", "-DPUNCHLINE_NO_SIMD",
                            *solve, "-I", tmp, "-c", driver, "-o", os.devnull], capture_output=True, text=True)
        check("exported header compiles warning-free without SIMD", p.returncode == 0, p.stderr[:2000])

    def raw(self, lines):
        p = subprocess.run([self.exe], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=300)
        return [r for r in p.stdout.split("\n") if r]

    def __call__(self, lines):
        return [[float(v) for v in r.split()] for r in self.raw(lines)]


def load_python(prof, tmp):
    path = os.path.join(tmp, "exported_profile.py")
    run("export", prof, "--to", "python", "-o", path)
    spec = importlib.util.spec_from_file_location("exported_profile", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CASES = [  # profile, a, points where a rounding starts at contact length a (local frame; from the
    # module's own unknown), the contact length where the growth starts (p'(s) = 0 below it) if it
    # has a growth route
    ("hertz_edge.prof", 2.0, lambda py, a: [], None),
    ("rounded.prof", 2.0, lambda py, a: [1.2], 1.2),
    ("rounded_wedge.prof", 3.0, lambda py, a: [1.2], None),
    ("power.prof", 2.0, lambda py, a: [], None),  # 2F1
    ("sympower.prof", 2.0, lambda py, a: [], None),  # 2F1
    ("flat_rounded.prof", 12.4, lambda py, a: [a / 2 - 5.0, a / 2 + 5.0], 10.0),
    # a 'solve' unknown b1 (the flat c = 10 ends at b1 from the left edge): the root solve exported
    ("flat_rounded_asym.prof", 12.4, lambda py, a: [py.unknown(a) - 10, py.unknown(a)], None),
    # not shipped: two roundings from different widths (the growth starts at the smaller one)
    ("two_roundings.prof", 2.0, lambda py, a: [1.25, 1.5], 1.25),
]
TEXTS = {"two_roundings.prof": "param A = 0.7\nparam R = 3\nparam b = 1.25\nparam b2 = 1.5\n"
                               "gap = rounded(b2, 5)/2 + rounded(b, R)\n"}

rng = random.Random(2026)
for name, a, rounding_starts, growth_start in CASES:
    with tempfile.TemporaryDirectory() as tmp:
        prof = os.path.join(src, "profiles", name)
        if name in TEXTS:
            prof = os.path.join(tmp, name)
            with open(prof, "w") as f:
                f.write(TEXTS[name])
        cpp = CppExport(prof, tmp)
        py = load_python(prof, tmp)
        starts = rounding_starts(py, a)
        x0 = py.frame_x0(a)
        py_bound = 1e-12

        # pressure: the extremes (edges, where a rounding starts) and random points, outside = 0
        ladder = [1e-11, 1e-9, 1e-6, 1e-3]
        local = [d * a for d in ladder] + [0.5 * a] + [a * (1 - d) for d in ladder]
        local += [s + d for s in starts for d in (-1e-7, 1e-7, -1e-3, 1e-3)]
        local += [a * rng.random() for _ in range(40)]
        xs = [x0 + t for t in local]
        want = exact(prof, "pressure", a, [dec(x) for x in xs])
        scale = max(abs(v) for v in want)
        got_cpp = [r[0] for r in cpp([f"pressure {a!r} {x!r}" for x in xs])]
        got_py = py.pressure(a, np.array(xs))

        def conditioning(x, w):
            # C++: the growth route near smooth edges (1e-12); without one (a 'solve' profile) the
            # closed forms hold 1e-12 too, but the edge's position comes from the unknown, known to
            # a few ulps: the point's conditioning |dp/dx| * 8 ulp on top (as test_compiled.cpp)
            d = min(x - x0, x0 + a - x)
            return 0 if cpp.growth else abs(w) / (2 * d) * 8 * 2.0 ** -52 * (abs(x0) + a)

        for t, x, w, c, p in zip(local, xs, want, got_cpp, got_py):
            near = min(x - x0, x0 + a - x) <= 1.001e-6 * a  # 1e-6 a, rounding included
            check(f"{name} cpp pressure at xi={t!r}", abs(c - w) <= 1e-12 * scale + conditioning(x, w), f"{c} vs {w}")
            check(f"{name} python pressure at xi={t!r}",
                  abs(p - w) <= (1e-9 if near and not cpp.growth else py_bound) * scale + conditioning(x, w),
                  f"{p} vs {w}")
        # the array form (SIMD blocks, runtime/routes_double.hpp) takes the same routes
        got_line = cpp([f"pressures {a!r} {len(xs)} " + " ".join(repr(x) for x in xs)])[0]
        bad = [(x, w, c) for x, w, c in zip(xs, want, got_line) if not abs(c - w) <= 1e-12 * scale + conditioning(x, w)]
        check(f"{name} cpp pressure array form", len(got_line) == len(xs) and not bad, str(bad[:3]))
        outside = [x0 - 0.1 * a, x0 + 1.1 * a]
        check(f"{name} pressure outside", list(py.pressure(a, np.array(outside))) == [0, 0] and
              [r[0] for r in cpp([f"pressure {a!r} {x!r}" for x in outside])] == [0, 0] and
              cpp([f"pressures {a!r} 2 {outside[0]!r} {outside[1]!r}"])[0] == [0, 0])

        # potentials below the surface: near the contact segment, beside it, far away
        ws = [complex(x0 + 0.3 * a, -1e-9 * a), complex(x0 + 0.7 * a, -1e-3 * a), complex(x0 - 0.2 * a, -1e-3),
              complex(x0 + 1.5 * a, -0.01 * a), complex(x0 + 0.5 * a, -3 * a), complex(1e3 * a, -1e3 * a)]
        ws += [complex(x0 + a * (3 * rng.random() - 1), -a * 2 * rng.random() - 1e-3) for _ in range(20)]
        # far out, where products of powers of w under- and overflow (phi' is 0 in double at 1e200 a)
        ws += [complex(x0 + 1e150 * a, -1e141 * a), complex(x0 - 6e199 * a, -8e199 * a), complex(x0, -1e300 * a)]
        for field in ("potential", "dpotential"):
            want = exact(prof, field, a, [f"{dec(w.real)}:{dec(w.imag)}" for w in ws])
            scale = max(abs(v) for v in want)
            got_cpp = [complex(*r) for r in cpp([f"{field} {a!r} {w.real!r} {w.imag!r}" for w in ws])]
            got_py = getattr(py, field)(a, np.array(ws))
            # the array form: both potentials per point, in blocks of every point given
            both = cpp([f"potentials {a!r} {len(ws)} " + " ".join(f"{w.real!r} {w.imag!r}" for w in ws)])[0]
            at = 0 if field == "potential" else 2
            got_line = [complex(both[4 * k + at], both[4 * k + at + 1]) for k in range(len(both) // 4)]
            check(f"{name} cpp {field} array form", len(got_line) == len(ws))
            for w, e, c, p, b in zip(ws, want, got_cpp, got_py, got_line):
                ref = abs(e) if abs(w) > 100 * a else scale  # far field: relative to the value
                check(f"{name} cpp {field} at {w}", abs(c - e) <= 1e-12 * ref, f"{c} vs {e}")
                check(f"{name} cpp {field} array form at {w}", abs(b - e) <= 1e-12 * ref, f"{b} vs {e}")
                check(f"{name} python {field} at {w}", abs(p - e) <= py_bound * ref, f"{p} vs {e}")
            # both sides of the cut: phi(conj w) = -conj(phi(w)) (a real pressure); the real axis
            # outside the contact is the limit from below (exact at z = -1e-30 a)
            up = [w.conjugate() for w in ws[:4]]
            for w, e, p in zip(up, want[:4], getattr(py, field)(a, np.array(up))):
                check(f"{name} python {field} above the surface at {w}", abs(p + e.conjugate()) <= py_bound * scale,
                      f"{p} vs {-e.conjugate()}")
            for w, e in zip(up, [complex(*r) for r in cpp([f"{field} {a!r} {w.real!r} {w.imag!r}" for w in up])]):
                check(f"{name} cpp {field} above the surface at {w}",
                      abs(e + want[up.index(w)].conjugate()) <= 1e-12 * scale)
            axis = [x0 - 0.5 * a, x0 + 1.7 * a]
            want_axis = exact(prof, field, a, [f"{dec(x)}:{-1e-30 * a!r}" for x in axis])
            got_axis = getattr(py, field)(a, np.array(axis, dtype=complex))
            got_axis_cpp = [complex(*r) for r in cpp([f"{field} {a!r} {x!r} 0" for x in axis])]
            for x, e, p, c in zip(axis, want_axis, got_axis, got_axis_cpp):
                check(f"{name} python {field} on the real axis at {x}", abs(p - e) <= py_bound * scale, f"{p} vs {e}")
                check(f"{name} cpp {field} on the real axis at {x}", abs(c - e) <= 1e-12 * scale, f"{c} vs {e}")

        # stresses (runtime/stresses.hpp on the exported potentials): normal load alone, and after
        # tangential loading to a stick zone of 0.9 a (where one exists: else slip everywhere), plane
        # strain and stress, at points 5% of a and more below the surface (near the surface a 'solve'
        # profile's potentials are not held at 1e-12, above). A profile with a parameter nu takes
        # its default (the exported P), which `eval --set nu` would change.
        sws = [(x0 + a * t, -a * d) for t, d in ((0.5, 0.05), (0.1, 0.2), (-0.3, 0.4), (1.2, 0.1), (0.8, 1.5))]
        has_nu = re.search(r"= nu \(default ([^)]+)\)", py.__doc__)
        nu_p = float(has_nu.group(1)) if has_nu else 0.3
        for astar, fr, nu, plane in ((0.0, 0.0, nu_p, "stress"), (0.9 * a, 0.5, nu_p, "strain")):
            sets = ["--set", f"a={dec(a)}", "--set", f"nu={dec(nu)}", "--plane", plane]
            if fr:
                sets += ["--set", f"astar={dec(astar)}", "--set", f"f={dec(fr)}"]
            rows = run("eval", prof, "--field", "stress", *sets, "--digits", "20",
                       "--at=" + ",".join(f"{dec(x)}:{dec(z)}" for x, z in sws)).split("\n")[1:]
            want = [[float(v) for v in r.split(",")[2:]] for r in rows if r]
            got = cpp([f"stress {a!r} {astar!r} {fr!r} {x!r} {z!r} {nu!r} {int(plane == 'strain')}" for x, z in sws])
            scale = max(abs(v) for r in want for v in r)
            for (x, z), e, c in zip(sws, want, got):
                check(f"{name} cpp stress (f = {fr}, {plane}) at {x}:{z}",
                      len(c) == 4 and all(abs(u - v) <= 1e-12 * scale for u, v in zip(c, e)), f"{c} vs {e}")
            # the Python module's (runtime/stresses_numpy.py, vectorised over the points)
            got_py = py.stress(a, astar, fr, np.array([x for x, _ in sws]), np.array([z for _, z in sws]), nu,
                               plane == "strain")
            for (x, z), e, p in zip(sws, want, got_py):
                check(f"{name} python stress (f = {fr}, {plane}) at {x}:{z}",
                      all(abs(u - v) <= py_bound * scale for u, v in zip(p, e)), f"{list(p)} vs {e}")
            # the array form (SIMD blocks of both potentials, runtime/routes_double.hpp)
            line = cpp([f"stresses {a!r} {astar!r} {fr!r} {nu!r} {int(plane == 'strain')} {len(sws)} " +
                        " ".join(f"{x!r} {z!r}" for x, z in sws)])[0]
            flat = [v for r in want for v in r]
            check(f"{name} cpp stress array form (f = {fr}, {plane})",
                  len(line) == len(flat) and all(abs(u - v) <= 1e-12 * scale for u, v in zip(line, flat)),
                  f"{line[:4]} vs {flat[:4]}")

        # just below the surface beside the contact, normal load: |phi| is 1e6 times the stresses
        # there, and Phibar + Phi must cancel before the small terms join; of each point's own values
        nws = [(x0 + 80 * a, -1e-5 * a), (x0 - 30 * a, -1e-7 * a)]
        rows = run("eval", prof, "--field", "stress", "--set", f"a={dec(a)}", "--set", f"nu={dec(nu_p)}", "--digits",
                   "20", "--at=" + ",".join(f"{dec(x)}:{dec(z)}" for x, z in nws)).split("\n")[1:]
        want = [[float(v) for v in r.split(",")[2:]] for r in rows if r]
        got = cpp([f"stress {a!r} 0.0 0.0 {x!r} {z!r} {nu_p!r} 1" for x, z in nws])
        got_py = py.stress(a, 0.0, 0.0, np.array([x for x, _ in nws]), np.array([z for _, z in nws]), nu_p, True)
        for (x, z), e, c, p in zip(nws, want, got, got_py):
            local = max(abs(v) for v in e)
            for tag, v in (("cpp", c), ("python", p)):
                check(f"{name} {tag} stress beside the contact at {x}:{z}",
                      all(abs(u - w) <= 1e-12 * local for u, w in zip(v, e)), f"{list(v)} vs {e}")

        # mechanics (runtime/mechanics_double.hpp and its NumPy port on the exported fields): the
        # traction by Coulomb's law and the tangential force at a stick zone of 0.87 a and, where the
        # growth route holds, of a (1 - 1e-3) (p(a) - p(a*) cancels: the growth between them); the
        # surface displacements with Dundurs' coupling, outside (next to the edges and far) and inside
        fr, beta = 0.5, 0.3
        for astar in (0.87 * a, a * (1 - 1e-3)) if cpp.growth else (0.87 * a,):
            x0s = py.frame_x0(astar)
            # (not at a centred sympower's apex, x = 0: there 4 x (a - x)/a^2 rounds to 1 + ulp and the
            # pressure's 2F1 feels (1 - z)^(3/4) ~ 1e-12, a defect of its closed form as printed)
            txs = [x0 + 0.45 * a, x0s + 1e-3 * astar, x0s + astar * (1 - 1e-3), x0s + 0.3 * astar,
                   x0 + a * (1 - 1e-4), x0 + 1e-4 * a]
            txs = [x for x in txs if x0 < x < x0 + a]
            sets = ["--set", f"a={dec(a)}", "--set", f"astar={dec(astar)}", "--set", f"f={dec(fr)}"]
            rows = run("eval", prof, "--field", "traction", *sets, "--digits", "20",
                       "--at=" + ",".join(dec(x) for x in txs)).split("\n")[1:]
            want = [float(r.split(",")[-1]) for r in rows if r]
            scale = max(abs(v) for v in want)
            got_cpp = cpp([f"tractions {a!r} {astar!r} {fr!r} {len(txs)} " + " ".join(repr(x) for x in txs)])[0]
            got_one = [r[0] for r in cpp([f"traction {a!r} {astar!r} {fr!r} {x!r}" for x in txs])]
            got_py = py.traction(a, astar, fr, np.array(txs))
            for x, w, c, o, p in zip(txs, want, got_cpp, got_one, got_py):
                for tag, v in (("cpp", c), ("cpp point", o), ("python", p)):
                    check(f"{name} {tag} traction (a* = {astar}) at {x}", abs(v - w) <= 1e-12 * scale, f"{v} vs {w}")
            (qw,), = [[float(v) for v in r.split(",")[1:]] for r in
                      run("eval", prof, "--field", "tforce", "--set", f"a={dec(a)}", "--set", f"f={dec(fr)}",
                          "--at=" + dec(astar), "--digits", "20").split("\n")[1:] if r]
            (qc,), = cpp([f"tforce {a!r} {astar!r} {fr!r}"])
            for tag, v in (("cpp", qc), ("python", py.tforce(a, astar, fr))):
                check(f"{name} {tag} tforce (a* = {astar})", abs(v - qw) <= 1e-12 * abs(qw), f"{v} vs {qw}")
        astar, xref = 0.87 * a, x0 + 3 * a
        uxs = [x0 - 2 * a, x0 - 1e-6 * a, x0 + 0.3 * a, x0 + 0.55 * a, x0 + a * (1 + 1e-6), x0 + 1.5 * a]
        for field in ("uz", "ux"):
            sets = ["--set", f"a={dec(a)}", "--set", f"astar={dec(astar)}", "--set", f"f={dec(fr)}",
                    "--set", f"beta={dec(beta)}", "--set", f"xref={dec(xref)}"]
            rows = run("eval", prof, "--field", field, *sets, "--digits", "20",
                       "--at=" + ",".join(dec(x) for x in uxs)).split("\n")[1:]
            want = [float(r.split(",")[-1]) for r in rows if r]
            scale = max(abs(v) for v in want)
            got_cpp = cpp([f"{field} {a!r} {astar!r} {fr!r} {beta!r} {xref!r} {len(uxs)} " +
                           " ".join(repr(x) for x in uxs)])[0]
            got_py = getattr(py, field)(a, astar, fr, beta, np.array(uxs), xref)
            for x, w, c, p in zip(uxs, want, got_cpp, got_py):
                for tag, v in (("cpp", c), ("python", p)):
                    check(f"{name} {tag} {field} at {x}", abs(v - w) <= 1e-12 * scale, f"{v} vs {w}")
        # under a load history's memory (the exports' Memory, a dict in Python) against eval --memory:
        # three pieces of alternating sign, the widest ending at a, as a fretting cycle leaves them
        widths, coeffs = [0.82 * a, 0.9 * a, 0.96 * a, a], [0.5, -0.5, 0.5]
        if all(py._has_contact(w, py.DEFAULT_PARAMETERS) for w in widths):
            mem_py = {"widths": widths, "coefficients": coeffs}
            memory = "--memory=" + ",".join(f"{dec(w)}:{dec(c)}" for w, c in zip(widths, coeffs)) + "," + dec(a)
            head = f"memory {len(coeffs)} " + " ".join(repr(v) for v in widths + coeffs)
            mxs = [x0 + t * a for t in (0.02, 0.2, 0.47, 0.93, 0.99)]  # not a centred apex (above)
            want = [float(r.split(",")[-1]) for r in run("eval", prof, "--field", "traction", "--set", f"a={dec(a)}",
                                                         memory, "--digits", "20", "--at=" + ",".join(
                                                             dec(x) for x in mxs)).split("\n")[1:] if r]
            scale = max(abs(v) for v in want)
            got_cpp = cpp([head, f"mtractions {len(mxs)} " + " ".join(repr(x) for x in mxs)])[0]
            for x, w, c, p in zip(mxs, want, got_cpp, py.traction_memory(mem_py, np.array(mxs))):
                for tag, v in (("cpp", c), ("python", p)):
                    check(f"{name} {tag} traction under a memory at {x}", abs(v - w) <= 1e-12 * scale, f"{v} vs {w}")
            qw = sum(c * (exact_scalar(prof, "force", [w1])[0][0] - exact_scalar(prof, "force", [w0])[0][0])
                     for w0, w1, c in zip(widths, widths[1:], coeffs))
            (qc,), = cpp([head, "mtforce"])
            for tag, v in (("cpp", qc), ("python", py.tforce_memory((widths, coeffs)))):
                check(f"{name} {tag} tforce under a memory", abs(v - qw) <= 1e-12 * abs(qw), f"{v} vs {qw}")
            for field in ("uz", "ux"):
                want = [float(r.split(",")[-1]) for r in run(
                    "eval", prof, "--field", field, "--set", f"a={dec(a)}", memory, "--set", f"beta={dec(beta)}",
                    "--set", f"xref={dec(xref)}", "--digits", "20",
                    "--at=" + ",".join(dec(x) for x in uxs)).split("\n")[1:] if r]
                scale = max(abs(v) for v in want)
                got_cpp = cpp([head, f"m{field} {a!r} {beta!r} {xref!r} {len(uxs)} " +
                               " ".join(repr(x) for x in uxs)])[0]
                got_py = getattr(py, field + "_memory")(a, mem_py, beta, np.array(uxs), xref)
                for x, w, c, p in zip(uxs, want, got_cpp, got_py):
                    for tag, v in (("cpp", c), ("python", p)):
                        check(f"{name} {tag} {field} under a memory at {x}", abs(v - w) <= 1e-12 * scale, f"{v} vs {w}")
            if hasattr(py, "stress_memory"):
                rows = run("eval", prof, "--field", "stress", "--set", f"a={dec(a)}", "--set", f"nu={dec(nu_p)}",
                           memory, "--digits", "20", "--at=" + ",".join(f"{dec(x)}:{dec(z)}" for x, z in sws))
                want = [[float(v) for v in r.split(",")[2:]] for r in rows.split("\n")[1:] if r]
                scale = max(abs(v) for r in want for v in r)
                line = cpp([head, f"mstresses {a!r} {nu_p!r} 1 {len(sws)} " +
                            " ".join(f"{x!r} {z!r}" for x, z in sws)])[0]
                got_py = py.stress_memory(a, mem_py, np.array([x for x, _ in sws]), np.array([z for _, z in sws]),
                                          nu_p, True)
                for k, ((x, z), e, p) in enumerate(zip(sws, want, got_py)):
                    check(f"{name} cpp stress under a memory at {x}:{z}",
                          all(abs(u - v) <= 1e-12 * scale for u, v in zip(line[4 * k:4 * k + 4], e)),
                          f"{line[4 * k:4 * k + 4]} vs {e}")
                    check(f"{name} python stress under a memory at {x}:{z}",
                          all(abs(u - v) <= py_bound * scale for u, v in zip(p, e)), f"{list(p)} vs {e}")
        # uz far out under normal load, each point relative to its own value (it grows like ln d): the
        # march's pieces span decades, a square edge's K / sqrt(d) stops at d = a
        far = [x0 - 1e50 * a, x0 - 1e3 * a, x0 + a + 1e10 * a, x0 + a + 1e300 * a]
        rows = run("eval", prof, "--field", "uz", "--set", f"a={dec(a)}", "--set", f"xref={dec(x0 + 0.3 * a)}",
                   "--digits", "20", "--at=" + ",".join(dec(x) for x in far)).split("\n")[1:]
        want = [float(r.split(",")[-1]) for r in rows if r]
        got_cpp = cpp([f"uz {a!r} 0.0 0.0 0.0 {x0 + 0.3 * a!r} {len(far)} " + " ".join(repr(x) for x in far)])[0]
        got_py = py.uz(a, 0.0, 0.0, 0.0, np.array(far), x0 + 0.3 * a)
        for x, w, c, p in zip(far, want, got_cpp, got_py):
            for tag, v in (("cpp", c), ("python", p)):
                check(f"{name} {tag} uz far out at {x}", abs(v - w) <= 1e-12 * abs(w), f"{v} vs {w}")

        # potentials within 1e-3 a of both edges, inside and outside, by the growth route. (Not
        # held: a 'solve' profile, which has no growth route in exported code: its closed forms
        # cancel there, 2e-8 of phi and 4e-4 of phi' at 1e-9 a.)
        near_ws = [complex(x0 + t * a, -z * a) for t, z in ((1e-7, 1e-8), (-1e-9, 1e-9), (1e-4, 1e-6), (1 - 1e-6, 1e-7),
                                                            (1 + 1e-8, 1e-10), (1 + 1e-4, 1e-4))]
        want_n = {f: exact(prof, f, a, [f"{dec(w.real)}:{dec(w.imag)}" for w in near_ws])
                  for f in (("potential", "dpotential") if cpp.growth else ())}
        for field in ("potential", "dpotential") if cpp.growth else ():
            scale = max(abs(v) for v in want_n[field])
            got_cpp = [complex(*r) for r in cpp([f"{field} {a!r} {w.real!r} {w.imag!r}" for w in near_ws])]
            got_py = getattr(py, field)(a, np.array(near_ws))
            both = cpp([f"potentials {a!r} {len(near_ws)} " + " ".join(f"{w.real!r} {w.imag!r}" for w in near_ws)])[0]
            at = 0 if field == "potential" else 2
            got_line = [complex(both[4 * k + at], both[4 * k + at + 1]) for k in range(len(near_ws))]
            for w, e, c, p, b in zip(near_ws, want_n[field], got_cpp, got_py, got_line):
                check(f"{name} cpp {field} near an edge at {w}", abs(c - e) <= 1e-12 * scale, f"{c} vs {e}")
                check(f"{name} cpp {field} array form near an edge at {w}", abs(b - e) <= 1e-12 * scale, f"{b} vs {e}")
                check(f"{name} python {field} near an edge at {w}", abs(p - e) <= 1e-12 * scale, f"{p} vs {e}")

        # a contact just past where its growth starts: every field's closed form cancels as
        # (a - start)/a; the exports integrate the growth instead, with p'(s) at s = start + sigma
        # from a kernel in sigma (exact offsets). Right at the start (1e-6, 1e-9) only where the
        # start is a double exactly (flat_rounded's c = 10): a rounded parameter moves it by an
        # ulp, which the fields feel as ulp/(a - start) in any program
        exact_start = growth_start is not None and Decimal(growth_start) == Decimal(str(growth_start))
        for past in ((1e-3, 1e-6, 1e-9) if exact_start else (1e-3,)) if growth_start else ():
            a2 = growth_start * (1 + past)
            (fw,), = exact_scalar(prof, "force", [a2])
            (fc,), = cpp([f"force {a2!r}"])
            check(f"{name} cpp force at {past} past the growth start", abs(fc - fw) <= 1e-12 * abs(fw), f"{fc} vs {fw}")
            fp = py.force(a2)
            check(f"{name} python force at {past} past the growth start", abs(fp - fw) <= 1e-12 * abs(fw),
                  f"{fp} vs {fw}")
            x2 = py.frame_x0(a2)
            xs2 = [x2 + t * a2 for t in (1e-6, 0.01, 0.3, 0.5, 0.8, 1 - 1e-6)]
            # where the roundings start and next to it (the distance to the edge nearly closes
            # as the growth runs back to its start)
            xs2 += [x2 + b + d * a2 for b in rounding_starts(py, a2) for d in (0, -1e-12, 1e-12, -1e-9, 1e-9)
                    if 0 < b + d * a2 < a2]
            want = exact(prof, "pressure", a2, [dec(x) for x in xs2])
            got = [r[0] for r in cpp([f"pressure {a2!r} {x!r}" for x in xs2])]
            for x, w, c, p in zip(xs2, want, got, py.pressure(a2, np.array(xs2))):
                check(f"{name} cpp pressure at {past} past the growth start at {x}", abs(c - w) <= 1e-12 * max(want),
                      f"{c} vs {w}")
                check(f"{name} python pressure at {past} past the growth start at {x}",
                      abs(p - w) <= 1e-12 * max(want), f"{p} vs {w}")
            ws2 = [complex(x2 + 0.4 * a2, -0.1 * a2), complex(x2 - 0.01 * a2, -1e-3 * a2), complex(x2 + 2 * a2, -a2),
                   complex(x2 + 1e-7 * a2, -1e-8 * a2)]
            for field in ("potential", "dpotential"):
                want = exact(prof, field, a2, [f"{dec(w.real)}:{dec(w.imag)}" for w in ws2])
                got = [complex(*r) for r in cpp([f"{field} {a2!r} {w.real!r} {w.imag!r}" for w in ws2])]
                for w, e, c, p in zip(ws2, want, got, getattr(py, field)(a2, np.array(ws2))):
                    for tag, v in (("cpp", c), ("python", p)):
                        check(f"{name} {tag} {field} at {past} past the growth start at {w}",
                              abs(v - e) <= 1e-12 * max(abs(u) for u in want), f"{v} vs {e}")

        # scalars: force, its density, the edge factors at two contact lengths
        for length in (0.85 * a, a):  # both beyond where each rounding starts
            (fw,), = exact_scalar(prof, "force", [length])
            (dw,), = exact_scalar(prof, "dforce", [length])
            kw = exact_scalar(prof, "edge", [length])[0]
            (fc,), (dc,) = cpp([f"force {length!r}", f"dforce {length!r}"])
            kc = cpp([f"edge {length!r}"])[0]
            # the scale of an edge factor: P/sqrt(a) (both are 0 where both edges are smooth)
            ksize = max(abs(kw[0]) + abs(kw[1]), abs(fw) / length ** 0.5)
            for tag, got_f, got_d, got_k in (("cpp", fc, dc, kc),
                                             ("python", py.force(length), py.dforce(length),
                                              [py.edge_left(length), py.edge_right(length)])):
                bound = 1e-12 if tag == "cpp" else py_bound
                check(f"{name} {tag} force({length})", abs(got_f - fw) <= bound * abs(fw), f"{got_f} vs {fw}")
                check(f"{name} {tag} dforce({length})", abs(got_d - dw) <= bound * abs(dw) + 1e-300, f"{got_d} vs {dw}")
                check(f"{name} {tag} edges({length})",
                      max(abs(got_k[0] - kw[0]), abs(got_k[1] - kw[1])) <= bound * ksize, f"{got_k} vs {kw}")
        # arrays of contact lengths
        check(f"{name} python force over an array", np.allclose(py.force(np.array([0.9 * a, a])),
                                                                [py.force(0.9 * a), py.force(a)], rtol=0, atol=0))
        if hasattr(py, "unknown"):
            # both solve the same limit condition to the last bits; no root: a clear error, no value
            # (not closer to a = c than 1e-3 c: as the roundings start, b1 - c -> 0, the residual's
            # closed forms lose digits like the p'(s) kernel as b -> a, ~1e-11 in b1 at a = c + 1e-4 c)
            lengths = [10.01, 10.5, a, 3 * a]
            got_cpp = [r[0] for r in cpp([f"unknown {v!r}" for v in lengths])]
            got_py = py.unknown(np.array(lengths))
            for v, c, p in zip(lengths, got_cpp, got_py):
                check(f"{name} unknown({v}): C++ and Python agree", abs(c - p) <= 1e-13 * abs(p) and 10 <= p <= v,
                      f"{c} vs {p}")
            (line,) = cpp.raw(["unknown 5"])
            check(f"{name} cpp unknown without a root", line.startswith("domain_error empty solve interval"), line)
            try:
                py.pressure(5.0, 0.0)
                check(f"{name} python pressure without a root raises", False)
            except ValueError as e:
                check(f"{name} python pressure without a root raises", "empty solve interval" in str(e), str(e))

# The NumPy module's parameters by name: a dict, keywords, the sequence, all the same numbers, and
# R = 40 as `eval --set R=40` has it (the exact backend at 20 digits); bad names and lengths are
# ValueErrors naming the profile's parameters.
with tempfile.TemporaryDirectory() as tmp:
    prof = os.path.join(src, "profiles", "flat_rounded.prof")
    py = load_python(prof, tmp)
    a, xs = 12.4, [-6.1, -5.0, 0.0, 5.5]
    seq = list(py.DEFAULT_PARAMETERS)
    seq[list(py.PARAMETER_NAMES).index("R")] = 40.0
    forms = {"keyword": py.pressure(a, xs, R=40), "dict": py.pressure(a, xs, {"R": 40}),
             "P=dict": py.pressure(a, xs, P={"R": 40.0, "c": 10}), "sequence": py.pressure(a, xs, seq)}
    # the same numbers to 4 ulps, not bit for bit: NumPy's SIMD loops round the last bit by the
    # arrays' alignment (measured: the stress below differs by 1-2 ulps with the environment's size)
    def same(u, v):
        u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
        return bool(np.all(np.abs(u - v) <= 4 * np.finfo(float).eps * np.max(np.abs(v))))

    for form, got in forms.items():
        check(f"parameters by name: {form} equals the sequence", same(got, forms["sequence"]))
    want = [float(r.split(",")[1]) for r in run("eval", prof, "--field", "pressure", "--set", f"a={dec(a)}",
                                                 "--set", "R=40", "--at=" + ",".join(dec(x) for x in xs),
                                                 "--digits", "20").split()[1:]]
    for x, w, g in zip(xs, want, forms["keyword"]):
        check(f"pressure(a, x, R=40) at {x} is eval's --set R=40", abs(g - w) <= 1e-12 * max(want), f"{g} {w}")
    check("stress: nu is its own argument, R a parameter",
          same(py.stress(a, 10.8, 0.5, 0.0, -1.0, 0.3, R=40), py.stress(a, 10.8, 0.5, 0.0, -1.0, 0.3, P=seq)))
    for bad, words in ((lambda: py.pressure(a, xs, Q=1), "unknown parameter Q"),
                       (lambda: py.pressure(a, xs, {"nope": 1}), "unknown parameter nope"),
                       (lambda: py.pressure(a, xs, (1.0, 2.0)), "P has 2 values")):
        try:
            bad()
            check(f"ValueError: {words}", False, "no error")
        except ValueError as e:
            check(f"ValueError: {words}", words in str(e) and "c, R, E, nu" in str(e), str(e))

# A formula term without a closed form (theory.md §11): the header carries its slope integrals
# (runtime/slope_double.hpp) with the kernels, held to the same 1e-12 of each field's scale; the
# NumPy module has no quadrature for it and is refused.
with tempfile.TemporaryDirectory() as tmp:
    prof = os.path.join(tmp, "roller.prof")
    with open(prof, "w") as f:
        f.write("param k = 0.02\nparam L = 6\nparam R = 200\nparam A = 1\nframe x0 = -a/2\nedges smooth smooth\n"
                "gap = k*(1 - cos(x/L)) + x^2/(2*R)\n")
    cpp = CppExport(prof, tmp)
    a = 7.9
    xs = [-a / 2 + a * t for t in (1e-9, 1e-6, 1e-3, 0.2, 0.5, 0.77, 1 - 1e-3, 1 - 1e-6, 1 - 1e-9)]
    want = exact(prof, "pressure", a, [dec(x) for x in xs])
    scale = max(abs(v) for v in want)
    got = [r[0] for r in cpp([f"pressure {a!r} {x!r}" for x in xs])]
    for x, w, c in zip(xs, want, got):
        check(f"formula cpp pressure at {x!r}", abs(c - w) <= 1e-12 * scale, f"{c} vs {w}")
    ws = [complex(0.3, -1e-6), complex(-a / 2 + 1e-4, -1e-4), complex(a, -2.0), complex(1e3 * a, -1e3 * a)]
    for field in ("potential", "dpotential"):
        want = exact(prof, field, a, [f"{dec(w.real)}:{dec(w.imag)}" for w in ws])
        scale = max(abs(v) for v in want)
        got = [complex(*r) for r in cpp([f"{field} {a!r} {w.real!r} {w.imag!r}" for w in ws])]
        for w, e, c in zip(ws, want, got):
            ref = abs(e) if abs(w) > 100 * a else scale
            check(f"formula cpp {field} at {w}", abs(c - e) <= 1e-12 * ref, f"{c} vs {e}")
    p = subprocess.run([exe, "export", prof, "--to", "python"], capture_output=True, text=True)
    check("formula python export refused", p.returncode == 2 and p.stdout == "" and "no quadrature" in p.stderr,
          p.stderr)

# LaTeX: every shipped profile's closed forms compile (pdflatex from texlive-latex-base)
pdflatex = shutil.which("pdflatex")
check("pdflatex installed (tools/install-deps.sh)", pdflatex is not None)
for name in sorted(f for f in os.listdir(os.path.join(src, "profiles")) if f.endswith(".prof")) if pdflatex else []:
    with tempfile.TemporaryDirectory() as tmp:
        run("export", os.path.join(src, "profiles", name), "--to", "latex", "--standalone",
            "-o", os.path.join(tmp, "forms.tex"))
        p = subprocess.run([pdflatex, "-halt-on-error", "-interaction=nonstopmode", "forms.tex"], cwd=tmp,
                           capture_output=True, text=True, timeout=300)
        check(f"{name}: exported LaTeX compiles", p.returncode == 0 and os.path.exists(os.path.join(tmp, "forms.pdf")),
              p.stdout[-2000:])
        log = open(os.path.join(tmp, "forms.log"), errors="replace").read() if p.returncode == 0 else ""
        wide = [float(v) for v in re.findall(r"Overfull \\hbox \(([0-9.]+)pt too wide\)", log)]
        check(f"{name}: the page holds every line (no overfull box over 3 pt)", max(wide, default=0) <= 3, str(wide))
        with open(os.path.join(tmp, "forms.tex")) as f:
            text = f.read()
        check(f"{name}: powers as a^{{3/2}}, not a^{{(\\frac{{3}}{{2}})}}",
              "^{(" not in text and "{(\\frac{1}{2} i)}" not in text, text[:500])
        blocks = text.count("\\begin{align}")
        check(f"{name}: one align block per field", blocks == 7, str(blocks))
        if name == "flat_rounded_asym.prof":  # trailing digits of a name are a subscript
            body = text[text.index("\\begin{align}"):]
            check("LaTeX subscripts", "b_{1}" in body and "R_{2}" in body and "b1" not in body and "R2" not in body)

# errors: an injected namespace is refused with a message and exit status 2
p = subprocess.run([exe, "export", os.path.join(src, "profiles", "hertz_edge.prof"), "--to", "cpp",
                    "--namespace", "x{}; int evil"], capture_output=True, text=True)
check("namespace refused", p.returncode == 2 and "--namespace" in p.stderr and p.stdout == "", p.stderr)

report()
