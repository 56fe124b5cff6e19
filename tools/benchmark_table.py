#!/usr/bin/env python3
"""The performance tables from `punchline-benchmark --json` output:

    build/punchline-benchmark --json profiles > bench.json
    python3 tools/benchmark_table.py bench.json docs/benchmark.md README.md

rewrites, in each file given, the lines between '<!-- benchmark:begin -->' and '<!-- benchmark:end -->'
(the full table) and between '<!-- trade:begin -->' and '<!-- trade:end -->' (the short table of what
each way of evaluating costs, README's). Prints the full table when no file is given. Given the
manifest of `punchline-benchmark --trade DIR` instead (DIR/manifest.json), it rewrites the lines
between '<!-- speed-accuracy:begin -->' and '<!-- speed-accuracy:end -->' with its table."""
import json
import sys
import textwrap

LABELS = {
    "pressure/compiled/1": "pressure, compiled (block kernels)",
    "pressure/compiled/all": "pressure, compiled, all cores",
    "pressure/hand-cpp/1": "pressure, theory.md §5 by hand in scalar C++ (g++ -O2)",
    "pressure/hand-numpy/1": "pressure, theory.md §5 by hand in NumPy",
    "pressure/export-cpp/1": "pressure, exported C++ header, array form (g++ -O2, the same SIMD flags)",
    "pressure/export-cpp-nosimd/1": "pressure, exported C++ header, array form, without SIMD",
    "pressure/export-cpp-point/1": "pressure, exported C++ header, one-point form in a loop",
    "pressure/export-numpy/1": "pressure, exported NumPy module",
    "stress/export-cpp/1": "stress, exported C++ header, array form (the same SIMD flags)",
    "stress/export-cpp-nosimd/1": "stress, exported C++ header, array form, without SIMD",
    "pressure/exact/1": "pressure, exact backend (17 digits)",
    "traction/compiled/1": "traction, compiled",
    "uz/compiled/1": "uz inside the contact (normal load: the gap relation), compiled",
    "ux-coupled-1000/compiled/1": "ux over the contact, tangential load with Dundurs' beta = 0.3 (the force "
    "left of each point; the march outside a* in the slip zones), 1e3 points",
    "ux-coupled-100000/compiled/1": "ux over the contact, the same, 1e5 points",
    "ux-coupled-1000000/compiled/1": "ux over the contact, the same, 1e6 points",
    "ux-normal-4096/compiled/1": "ux over the contact, normal load with beta = 0.3 (the force left of each "
    "point alone), 4096 points (the shortest line that takes a table of panels)",
    "ux-normal-100000/compiled/1": "ux over the contact, the same, 1e5 points",
    "ux-normal-1000000/compiled/1": "ux over the contact, the same, 1e6 points",
    "force-table-setup/compiled/1": "set-up of a long line's table of the force (ns per line)",
    "ux-coupled-near-edge/compiled/1": "ux, the same, 1e3 points within 1e-3 a of the left edge (growth routes)",
    "uz-outside-1000/compiled/1": "uz outside the contact, 1e3 points over 3 a (the march from the edges)",
    "uz-outside-10000/compiled/1": "uz outside the contact, 1e4 points over 3 a",
    "uz-outside-100000/compiled/1": "uz outside the contact, 1e5 points over 3 a",
    "potential/compiled/1": "potential phi, compiled (complex SIMD lanes)",
    "dpotential/compiled/1": "potential derivative phi', compiled",
    "potentials/compiled/1": "phi and phi' together (one block kernel), compiled",
    "stress-scaling/compiled/1": "stress, compiled, one call",
    "stress/compiled/1": "stress (4 components + von Mises), compiled",
    "stress/compiled/all": "stress, compiled, all cores",
    "stress/exact/1": "stress, exact backend (17 digits)",
    "pressure-setup/compiled/1": "set-up per (profile, a): a block of 2 points",
    "pressure-scaling/compiled/1": "pressure, compiled, one block",
    "pressure-near-edge/compiled/1": "pressure within 1e-3 a of a smooth edge (growth route)",
    "pressure-growth-start/compiled/1": "pressure at a = c (1 + 1e-6) (growth route)",
    "pressure-asym/compiled/1": "flat_rounded_asym pressure, a = 12.4 (unknown solved per a)",
    "pressure-asym-near-start/compiled/1": "flat_rounded_asym pressure, 2% past its start (exact fallback)",
}


# the short table: (label, benchmark row of the pressure, of the stress)
TRADE = [
    ("compiled backend, one core", "pressure/compiled/1", "stress/compiled/1"),
    ("compiled backend, all cores", "pressure/compiled/all", "stress/compiled/all"),
    ("exported C++ header", "pressure/export-cpp/1", "stress/export-cpp/1"),
    ("exported NumPy module", "pressure/export-numpy/1", None),
    ("the closed form typed by hand in scalar C++", "pressure/hand-cpp/1", None),
    ("the closed form typed by hand in NumPy", "pressure/hand-numpy/1", None),
    ("exact backend, 17 digits", "pressure/exact/1", "stress/exact/1"),
]


def trade(bench):
    ns = {r["name"]: r["ns_per_point"] for r in bench["rows"]}
    cell = lambda name: f"{ns[name]:.3g}" if name in ns else ""
    lines = [f"| ns/point ({bench['machine']}, {bench['date']}) | pressure | stress |", "|---|---|---|"]
    return lines + [f"| {label} | {cell(p)} | {cell(s) if s else ''} |" for label, p, s in TRADE]


def table(bench):
    head = (f"{bench['profile']} at a = {bench['a']} (a* = 10.8, f = 0.5 where it applies), {bench['machine']}, "
            f"{bench['cores']} cores, {bench['date']}; medians; error: the largest difference relative to the "
            "field's scale, against the exact backend (the exported NumPy module: against the hand-written one)")
    lines = textwrap.wrap(head, 100) + ["", "| | ns/point | points | cores | max rel. error |", "|---|---|---|---|---|"]
    for r in bench["rows"]:
        err = f"{r['max_rel_error']:.1e}" if "max_rel_error" in r else ""
        ns = r["ns_per_point"]
        lines.append(f"| {LABELS.get(r['name'], r['name'])} | {ns:.3g} | {r['points']:.0e} | {r['cores']} | {err} |")
    return lines


def speed_accuracy(manifest):
    """The rows of `punchline-benchmark --trade`: time per point and error against 80 digits."""
    lines = textwrap.wrap(f"{manifest['machine']}, one core, {manifest['date']}; medians; error: the largest "
                          "difference relative to the sample's largest pressure, against the exact backend at "
                          "80 digits", 100)
    lines += ["", "| profile | backend | setting | ns/point | max error |", "|---|---|---|---|---|"]
    for r in manifest["rows"]:
        err = "reference" if r["max_error"] is None else f"{r['max_error']:.1e}"
        lines.append(f"| {r['profile']} | {r['backend']} | {r['setting']} | {r['ns_per_point']:.3g} | {err} |")
    return lines


def main():
    with open(sys.argv[1]) as f:
        bench = json.load(f)
    trade_run = bool(bench["rows"]) and "setting" in bench["rows"][0]
    if len(sys.argv) < 3:
        print("\n".join(speed_accuracy(bench) if trade_run else table(bench)))
        return
    for path in sys.argv[2:]:
        with open(path) as f:
            text = f.read().split("\n")
        markers = [("speed-accuracy", speed_accuracy(bench))] if trade_run else [("benchmark", table(bench)),
                                                                                 ("trade", trade(bench))]
        for marker, rows in markers:
            if f"<!-- {marker}:begin -->" in text:
                begin, end = text.index(f"<!-- {marker}:begin -->"), text.index(f"<!-- {marker}:end -->")
                text = text[:begin + 1] + rows + text[end:]
        with open(path, "w") as f:
            f.write("\n".join(text))


if __name__ == "__main__":
    main()
