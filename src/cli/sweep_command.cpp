// `punchline sweep SCENE --vary NAME=VALUES ... [-o FILE.csv]`: a parameter study (sweep.hpp).
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "sweep_mpi.hpp"
#include "punchline/grid.hpp"
#include "punchline/output.hpp"
#include "punchline/sweep.hpp"

namespace punchline::cli {

namespace {

struct Options {
    std::string scene, out, report, schedule = "queue";
    std::vector<std::string> vary;
    int step = 0;
    unsigned threads = 0;
    bool force = false;
};

// What a sweep needs before its first point; the destination is checked on the writer only.
struct Prepared {
    Prepared(const Options& o, const MpiSession* mpi, bool writer)
        : schedule(parse_schedule(o.schedule)), sweep(make_sweep(o, mpi)) {
        const std::string out = o.out.empty() ? scene_output_folder(o.scene, ".sweep.csv") : o.out;
        if (writer) output = std::make_unique<SweepOutput>(sweep, out, o.force);
    }
    // the scene read before --vary is parsed: a bad scene is the error reported, whatever else is
    // wrong (as constructor arguments the two would be taken in an unspecified order)
    static Sweep make_sweep(const Options& o, const MpiSession* mpi) {
        const Scene scene = load_scene(o.scene);
        return Sweep(scene, request(o, mpi));
    }
    static SweepRequest request(const Options& o, const MpiSession* mpi) {
        SweepRequest q;
        for (const std::string& v : o.vary) q.axes.push_back(parse_vary(v));
        if (!o.report.empty())
            for (const std::string& r : split_text(o.report, ',')) q.report.push_back(r);
        q.step = o.step;
        // under MPI the cores of a machine are shared by its ranks
        q.threads = o.threads || !mpi ? o.threads : std::max(1u, hardware_threads() / unsigned(mpi->local_size()));
        return q;
    }
    Schedule schedule;
    Sweep sweep;
    std::unique_ptr<SweepOutput> output;  // the writer's, checked before any work
};

// Under mpirun every rank runs this: each builds the sweep (so each finds the same errors), rank 0
// alone checks the destination, prints and writes; the others are silent. A set-up error is reported
// while MPI is up, then rank 0's status broadcast. Only rank 0 exits with it: mpirun kills the job at
// the first rank that exits non-zero, which could cut rank 0 off before it said why.
int run(const Options& o) {
    std::unique_ptr<MpiSession> mpi;
    if (launched_by_mpi()) mpi = std::make_unique<MpiSession>();
    const bool writer = !mpi || mpi->rank() == 0;
    if (!writer) std::freopen("/dev/null", "w", stdout), std::freopen("/dev/null", "w", stderr);
    std::unique_ptr<Prepared> ready;
    int failed = 0;
    try {
        ready = std::make_unique<Prepared>(o, mpi.get(), writer);
    } catch (...) {
        if (!mpi) throw;
        failed = report_error(std::current_exception());
    }
    if (mpi) {  // rank 0's status is the job's: the others exit 0 unless they alone failed
        const int status = mpi->from_rank0(failed);
        if (status) return writer ? status : 0;
        if (failed) return failed;
    }
    Sweep& sweep = ready->sweep;
    const auto start = std::chrono::steady_clock::now();
    std::vector<SweepRow> rows;
    if (mpi) {
        rows = mpi->run(sweep, ready->schedule);
    } else {
        Progress bar("sweep", static_cast<long>(sweep.size()));
        rows = sweep.run(0, sweep.size(), &bar);
    }
    if (!writer) return 0;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const SweepOutput::Written w = ready->output->write(sweep, rows, command_line());
    for (const std::string& m : w.warnings) std::cerr << "punchline: warning: " << m << "\n";
    std::size_t admissible = 0;
    for (const SweepRow& r : rows) admissible += r.admissible == "yes";
    std::cout << "swept " << rows.size() << " points (" << admissible << " admissible) at step " << sweep.step()
              << " in " << seconds << " s";
    if (mpi) std::cout << " on " << mpi->size() << " ranks (" << o.schedule << ")";
    std::cout << "\n";
    const std::vector<std::string> d = sweep.derivations();
    if (d.size() > 1 || (d.size() == 1 && !d[0].empty())) {
        std::cout << "  derived " << d.size() << " time" << (d.size() > 1 ? "s" : "") << ", once for each of: ";
        for (std::size_t i = 0; i < d.size(); ++i) std::cout << (i ? "; " : "") << d[i];
        std::cout << "\n";
    }
    std::cout << "wrote " << w.files[0] << ", " << w.files[1] << " and " << w.files[2] << "/ (" << w.figures.size()
              << " figures)\n";
    return 0;
}

}  // namespace

std::function<int()> add_sweep(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand(
        "sweep", "Parameter study: a scene's load history at every combination of varied values, on all cores");
    c->footer(
        "VALUES are LO:HI:N (N points, both ends) or a list V1,V2,... NAME is a profile parameter, friction,\n"
        "material.E, material.nu, material.punch.E, material.punch.nu, or the K-th step's entry as the scene\n"
        "names it: normal.K.contact, normal.K.force, tangential.K.stick, tangential.K.force.\n"
        "Reports: force, contact, tforce, stick, peak_pressure (and x), max_von_mises (and x, z).\n"
        "Example:\n  punchline sweep profiles/jaeger2002_fem.scene --vary R=40:120:9 --vary friction=0.3,0.5 \\\n"
        "      --step 5 --report force,tforce,contact,peak_pressure,max_von_mises -o study.csv");
    c->add_option("scene", o->scene, "Scene file (.scene, TOML)")->required();
    c->add_option("--vary", o->vary, "NAME=LO:HI:N or NAME=V1,V2,... (repeat for a product)")->required();
    c->add_option("--step", o->step, "The step reported (1-based; default: the last)");
    c->add_option("--report", o->report, "Quantities, comma-separated (default: all that apply to the step)");
    c->add_option("--threads", o->threads, "Worker threads (default: all cores; under mpirun, shared by the ranks)");
    c->add_option("--schedule", o->schedule,
                  "Under mpirun: how points go to the ranks, 'queue' (chunks as each rank is free, the default) or "
                  "'blocks' (one contiguous block each)");
    c->add_option("-o,--output", o->out,
                  "The CSV (default SCENE_NAME.sweep.csv); beside it STEM.json and STEM.figures/. An existing CSV "
                  "is replaced only when punchline wrote it");
    c->add_flag("--force", o->force, "Replace existing outputs that punchline did not write");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
