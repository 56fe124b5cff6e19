// Parameter studies (`punchline sweep`): a scene's load history run at every point of a Cartesian
// product of varied values, reporting scalars at one step (forces, lengths, the peak pressure, the
// maximum von Mises stress and where). Derivation and kernels are made once per sweep (once per
// distinct value of a structural parameter); each point then runs in double precision on the
// compiled kernels, points spread over all cores.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "punchline/scene.hpp"

namespace punchline {

class Progress;

// One varied quantity, named as the scene file names it: a profile parameter (`R`, or
// `parameters.R`), `friction`, `material.E`, `material.nu`, `material.punch.E`,
// `material.punch.nu`, or the K-th [[normal]] / [[tangential]] table's entry
// (`normal.3.force`, `normal.1.contact`, `tangential.2.stick`, `tangential.1.force`; a step given
// by its length becomes one given by its force when the force is varied, and the other way round).
struct SweepAxis {
    std::string name;
    std::vector<GiNaC::numeric> values;  // exact: ranges are LO + (HI - LO) i / (N - 1)
};
// NAME=LO:HI:N (N >= 2 points, both ends included) or NAME=V1,V2,... (decimals, read exactly).
// Throws UsageError naming `spec`.
SweepAxis parse_vary(const std::string& spec);

// What a sweep can report: one list, each with its CSV columns.
struct SweepQuantity {
    std::string name;                  // as --report takes it
    std::vector<std::string> columns;  // its columns in the CSV
    bool tangential;                   // needs a [[tangential]] step
    std::string meaning;
    bool per_cycle = false;  // of a closed cycle of a [[step]] history: reported only when asked
};
const std::vector<SweepQuantity>& sweep_quantities();

// The maximum of von Mises stress is sought in the box x0 - a/2 <= x <= x0 + 3a/2,
// -a <= z <= -1e-9 a below the contact [x0, x0 + a]: from the local maxima of a coarse grid (81 x 40,
// denser towards the surface; up to three, within 5% of the best) by Nelder and Mead's simplex
// (GSL's nmsimplex2), stopped when the simplex is smaller than about 1e-6 a. The peak pressure:
// the best of 256 points across the contact refined by Brent's method (GSL) to 1e-6 a. A smooth
// maximum's value is then within ~1e-12 of its own; one on a kink or the box's edge within ~1e-6.
// At a square edge with a load both are infinite there.
struct SweepTolerances {
    double position = 1e-6;  // of the optimisers, relative to a
    double surface = 1e-9;   // the box's top, -surface a
};

struct SweepRequest {
    std::vector<SweepAxis> axes;
    int step = 0;                     // 1-based, in the history's order; 0: the last
    std::vector<std::string> report;  // quantities; empty: every one that applies to the step
    unsigned threads = 0;             // 0: all hardware threads
};

// One point's result: a value per reported column (NaN where the point is not admissible), and
// "yes" or the reason it is not.
struct SweepRow {
    std::vector<double> values;
    std::string admissible;
};

// A checked sweep: nothing is derived until the first run().
class Sweep {
public:
    // Throws UsageError for an unknown name (with the nearest one), a step out of range, a
    // quantity that needs a tangential step at a normal one, or a scene that needs an exact backend.
    Sweep(const Scene& scene, SweepRequest request);
    ~Sweep();
    Sweep(const Sweep&) = delete;
    Sweep& operator=(const Sweep&) = delete;

    std::size_t size() const { return size_; }  // points: the product of the axes' sizes
    const std::vector<SweepAxis>& axes() const { return request_.axes; }
    std::vector<std::size_t> index(std::size_t point) const;  // each axis' index, the first axis slowest
    // an axis value as the CSV prints it: a terminating decimal exactly ("0.3"), else the shortest
    // round trip of its double ("0.22105263157894736", from 0.2:0.6:20)
    std::string value_text(std::size_t axis, std::size_t i) const;
    const std::vector<std::string>& quantities() const { return report_; }
    std::vector<std::string> value_columns() const;  // the quantities' columns
    int step() const { return step_; }
    const Scene& scene() const { return scene_; }

    // Points [begin, end) on the request's threads, each chunk of points ticked on `progress`
    // (grid.hpp; may be null). A point's row depends on nothing but its values: any split of the
    // points (over threads, calls or processes) gives the same rows.
    std::vector<SweepRow> run(std::size_t begin, std::size_t end, Progress* progress = nullptr);
    unsigned threads() const { return request_.threads; }
    void set_threads(unsigned n) { request_.threads = n; }

    // The distinct structural parameter values derived so far ("alpha = 3/2"; "" for a profile
    // without structural parameters): one derivation each.
    std::vector<std::string> derivations() const;
    std::vector<std::string> warnings() const { return warnings_; }

    // The CSV: the axes' columns, the quantities' columns and `admissible`; a row per point, the
    // first axis slowest. Varied values exactly as decimals, doubles as their shortest round trip.
    std::string csv(const std::vector<SweepRow>& rows) const;

    struct Impl;

private:
    Scene scene_;
    SweepRequest request_;
    std::vector<std::string> report_;
    int step_ = 0;
    std::size_t size_ = 1;
    std::vector<std::string> warnings_;
    std::unique_ptr<Impl> impl_;
};

class OutputFile;
class OutputFolder;

// Where a sweep's results go, checked before any work: the CSV at `csv_path`, its JSON sidecar
// CSV_STEM.json (scene, varied values, step, quantities, derivations, the command, versions), and
// CSV_STEM.figures/, a figure of each reported quantity against the first axis, one curve per value
// of the other axes (PNGs where gnuplot runs, else their data and scripts). Each is written whole and
// renamed into place at write() (output.hpp); the CSV replaces an existing file only when the
// sidecar beside it says punchline wrote it, or with `force`.
class SweepOutput {
public:
    SweepOutput(const Sweep& sweep, const std::string& csv_path, bool force);
    ~SweepOutput();
    SweepOutput(const SweepOutput&) = delete;
    SweepOutput& operator=(const SweepOutput&) = delete;

    struct Written {
        std::vector<std::string> files;    // the CSV, the sidecar, the figures' folder
        std::vector<std::string> figures;  // PNGs drawn
        std::vector<std::string> warnings;
    };
    // `rows`: every point of the sweep, in order.
    Written write(const Sweep& sweep, const std::vector<SweepRow>& rows, const std::string& command);

private:
    std::string csv_path_, json_path_, figures_path_;
    std::unique_ptr<OutputFile> csv_, json_;
    std::unique_ptr<OutputFolder> figures_;
};

}  // namespace punchline
