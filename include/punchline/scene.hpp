// Stage records for scenes: a profile, a material, a load history and the outputs wanted.
// A scene is planned (which fields, at which steps, on which points) before anything is derived,
// so that only the fields the outputs need are derived.
#pragma once

#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "punchline/exact_backend.hpp"
#include "punchline/material.hpp"
#include "punchline/mechanics.hpp"
#include "punchline/profile.hpp"

namespace punchline {

// A step of the load history. [[normal]] and [[tangential]] steps (a normal loading, then a
// monotonic tangential one at its final contact) or [[step]] entries (`general`: any history, each
// setting the normal load, the tangential force, or both, along a straight line in (P, Q)).
struct LoadStep {
    enum class Kind { normal, tangential, general } kind;
    std::optional<GiNaC::numeric> length;  // contact length a, or stick length a* (tangential)
    std::optional<GiNaC::numeric> force;   // P, or Q (tangential)
    SourceLocation where;
    std::optional<GiNaC::numeric> tangential;  // general: the tangential force Q, signed
};

struct Points {
    std::vector<GiNaC::numeric> x;  // a line: x; a grid: x by z
    std::vector<GiNaC::numeric> z;  // empty for lines on the surface
};

struct OutputRequest {
    std::string field;       // pressure, traction, uz, ux, stress
    std::vector<int> steps;  // 1-based, in the order of the history
    Points points;
    std::optional<GiNaC::numeric> xref;  // displacement datum
    SourceLocation where;
};

// A figure of an output (plot.hpp): curves of a surface field over the steps, or a map of one
// stress component per step. Written as NAME.png with its script NAME.gp and data NAME_stepN.csv.
struct PlotRequest {
    OutputRequest data;                 // what is evaluated, as an [[output]]
    std::string name;                   // default plot_FIELD (plot_FIELD_2, ... when several)
    std::string component;              // stress: sigma_x, sigma_z, tau_xz or von_mises (the default)
    std::string title, xlabel, ylabel;  // empty: a default
    int width = 900, height = 0;        // height 0: 560 for curves, a map's from its grid (equal axes)
    bool loop = false;                  // kind = "loop": Q against delta from history.csv, no `data`
};

// A reference table (`punchline table`): fields at fixed points of every step (or of `steps`), as
// many digits as asked, each checked by re-evaluating the whole table with more digits. Points not
// given: defaults chosen from the largest contact (reference_table.cpp).
constexpr std::size_t max_table_points = 100000;  // surface and body points together
struct TableRequest {
    std::vector<GiNaC::numeric> x;                                // on the surface: pressure, traction
    std::vector<std::pair<GiNaC::numeric, GiNaC::numeric>> body;  // (x, z), z < 0: stresses
    std::vector<int> steps;                                       // 1-based; empty: every step
    int digits = 20;
    SourceLocation where;
};

struct Scene {
    std::string file;
    Profile profile;
    ValueMap parameters;  // overrides of the profile's parameters
    MaterialPair material;
    GiNaC::numeric friction = 0;
    std::vector<LoadStep> steps;
    std::vector<OutputRequest> outputs;
    std::vector<PlotRequest> plots;
    std::optional<TableRequest> table;  // [table]
    // [history] xref: the datum of the punch's tangential displacement in history.csv ([[step]]
    // scenes); absent: 10 contact lengths right of the largest contact's right edge
    std::optional<GiNaC::numeric> history_xref;
    int digits = 17;
    // "exact", or "compiled": every output from generated kernels in double precision, grids
    // spread over all cores (the load history is solved on the exact backend), or "quadrature":
    // the same from kernels that integrate every term from its slope (QuadratureRoutes, at its
    // default tolerance). Empty (not given): compiled where it exists (digits <= 17), else exact.
    std::string backend;
    // whether the history is of [[step]] entries (a scene has those or [[normal]]/[[tangential]] ones)
    bool general_history() const { return !steps.empty() && steps[0].kind == LoadStep::Kind::general; }
};

// Reads a TOML scene; the profile path is relative to the scene file. Throws ProfileError
// (FILE:LINE:COL) for a bad scene or profile, UsageError for a missing file.
Scene load_scene(const std::string& path);

// Where a step ended slipping: the widths in (width, a] moved with the coefficient sign * f, so the
// slip zones are the contact outside the stick zone of length `width`.
struct SlipState {
    GiNaC::numeric width;
    int sign;
};

struct StepState {
    int number;
    LoadStep::Kind kind;
    GiNaC::numeric a, P;
    std::optional<GiNaC::numeric> astar, Q;  // astar: a [[tangential]] step's stick length
    FrictionMemory<GiNaC::numeric> memory;   // the state of friction every field reads (friction.hpp)
    std::optional<SlipState> slip;           // general steps: the slip zone at the step's end, if any
    // general steps: int Q d(delta) / (A/pi) along the history so far (runtime/history.hpp's work);
    // where the step returns to an earlier step's state, that step (`cycle_from`) and the energy
    // dissipated over the cycle between them
    std::optional<GiNaC::numeric> work, energy;
    std::optional<int> cycle_from;
};

struct RunReport {
    std::vector<StepState> steps;
    std::vector<std::string> files;    // written, relative to the output folder
    std::vector<std::string> needed;   // the closed forms the job needs (the manifest's derived_fields)
    std::vector<std::string> derived;  // those the derivation stage produced in this process (a subset:
                                       // kernels found in the cache derive nothing)
    std::vector<std::string> warnings;
    std::vector<std::string> figures;  // the PNGs drawn (none without gnuplot: their data and scripts only)
};

// The load history: each step's lengths and forces, solving P(a) = P and Q(a*) = Q by bisection at
// the backend's precision where forces are given; every step is checked for admissibility.
std::vector<StepState> solve_history(const Scene& scene, ExactBackend& b, ExactMechanics& m);

// A zone of the contact at the end of a [[step]] (general) step: stick, or slip in `direction` (the
// sign of the traction there); a step's zones run left to right over the contact.
struct StepZone {
    bool stick;
    GiNaC::numeric left, right;
    int direction;
};
std::vector<StepZone> step_zones(ExactBackend& b, const StepState& s);

// The warning for a material pair whose normal and tangential problems are coupled by more than
// 1% (|Dundurs' beta| > 0.01): the contact solution is the uncoupled one.
std::optional<std::string> coupling_warning(const MaterialPair& material);

// Runs the scene into the folder `out_dir`: one CSV per output and step, and manifest.json. The
// folder is written as an OutputFolder (output.hpp): checked before any work, renamed into place
// at the end, never replacing what punchline did not write unless `force`; a failed or
// interrupted run leaves the destination as it was.
RunReport run_scene(const Scene& scene, const std::string& out_dir, bool force = false);
// The default folder of a scene's job: the scene's name without ".scene", in the current folder,
// with `suffix` (run: ".out", table: ".table").
std::string scene_output_folder(const std::string& scene, const std::string& suffix);

struct TableReport {
    std::vector<StepState> steps;
    std::vector<std::string> files;
    int digits;              // printed
    int check_digits;        // of the re-evaluation that confirms them: digits + 20
    int settled_digits;      // the most any value needed (check_digits, unless some needed more)
    long values, rechecked;  // values in the table; those that needed more than check_digits
    std::vector<std::string> warnings;
};

// The reference table of `request` into the folder `out_dir` (an OutputFolder, as run_scene's):
// steps.csv, surface.csv, stress.csv, table.json (the same values with the profile, parameters,
// material and `command`) and manifest.json. Every value is evaluated on the exact backend with
// `digits` digits, then again, load history included, with 20 more: a value is written only when
// its printed digits agree (else more digits again, up to 160).
TableReport write_reference_table(const Scene& scene, const TableRequest& request, const std::string& out_dir,
                                  bool force, const std::string& command);

}  // namespace punchline
