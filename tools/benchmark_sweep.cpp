// `punchline-benchmark --sweep [POINTS]`: points per second of a parameter study of the paper's scene
// (R and friction, the maximum von Mises stress at step 5), as a user runs it: `punchline sweep` on
// one core, on all cores, and under `mpirun -np 2` with one thread a rank (both schedules), each a
// child process timed by its own report. The CSVs must be byte-identical.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "benchmark_support.hpp"
#include "punchline/output.hpp"

namespace bench {

namespace fs = std::filesystem;

namespace {

struct SweepRun {
    std::string name;
    unsigned cores;
    double seconds = NAN;  // the sweep's own time (derivation included), NaN: did not run
    bool same = false;     // its CSV equals the one-core run's
    std::string note;
};

// The sweep's time as it reports it ("swept N points ... in S s"), or NaN with why.
double run_sweep(const std::vector<std::string>& argv, const fs::path& dir, const fs::path& csv, std::string& note) {
    const fs::path log = dir / "log.txt";
    const punchline::ChildResult r = punchline::run_child_process(argv, log, 3600, dir);
    const std::string text = punchline::read_text(log);
    std::smatch m;
    if (r.state != punchline::ChildResult::finished || r.status != 0 || !fs::exists(csv) ||
        !std::regex_search(text, m, std::regex(R"(in ([0-9.e+-]+) s)"))) {
        note = text.substr(0, 300);
        return NAN;
    }
    return std::stod(m[1]);
}

}  // namespace

int sweep_benchmark(const std::string& profiles_dir, long points, bool json) {
    const std::string punchline = (fs::canonical("/proc/self/exe").parent_path() / "punchline").string();
    const std::string scene = fs::absolute(fs::path(profiles_dir) / "jaeger2002_fem.scene").string();
    input_text(profiles_dir, "jaeger2002_fem.scene", "scene");  // a missing scene: one error, not four rows
    const fs::path dir = fs::temp_directory_path() / ("punchline-benchmark-sweep-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const long side = std::max(2L, std::lround(std::sqrt(double(points))));
    const std::vector<std::string> study = {"sweep",    scene,
                                            "--vary",   "R=40:120:" + std::to_string(side),
                                            "--vary",   "friction=0.2:0.6:" + std::to_string(side),
                                            "--step",   "5",
                                            "--report", "force,tforce,peak_pressure,max_von_mises"};
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    auto with = [&](std::vector<std::string> prefix, const std::vector<std::string>& extra, const std::string& out) {
        prefix.push_back(punchline);
        prefix.insert(prefix.end(), study.begin(), study.end());
        prefix.insert(prefix.end(), extra.begin(), extra.end());
        prefix.insert(prefix.end(), {"-o", (dir / out).string(), "--force"});
        return prefix;
    };
    std::vector<std::string> mpirun = {"mpirun", "--oversubscribe", "-np", "2"};
    if (::geteuid() == 0) mpirun.insert(mpirun.begin() + 1, "--allow-run-as-root");
    struct Plan {
        std::string name, csv;
        std::vector<std::string> argv;
        unsigned cores;
    };
    const std::vector<Plan> plans = {
        {"sweep/compiled/1", "one.csv", with({}, {"--threads", "1"}, "one.csv"), 1},
        {"sweep/compiled/all", "all.csv", with({}, {}, "all.csv"), cores},
        {"sweep/mpi-2-queue/1", "queue.csv", with(mpirun, {"--threads", "1", "--schedule", "queue"}, "queue.csv"), 2},
        {"sweep/mpi-2-blocks/1", "blocks.csv", with(mpirun, {"--threads", "1", "--schedule", "blocks"}, "blocks.csv"),
         2},
    };
    std::vector<SweepRun> runs;
    for (const Plan& p : plans) {
        SweepRun r{p.name, p.cores, NAN, false, ""};
        r.seconds = run_sweep(p.argv, dir, dir / p.csv, r.note);
        r.same = punchline::read_text(dir / p.csv) == punchline::read_text(dir / "one.csv");
        runs.push_back(r);
    }
    fs::remove_all(dir);
    const long n = side * side;
    if (json) {
        nlohmann::json j = {{"scene", "jaeger2002_fem.scene"},
                            {"points", n},
                            {"machine", machine()},
                            {"rows", nlohmann::json::array()}};
        for (const SweepRun& r : runs) {
            nlohmann::json o = {{"name", r.name}, {"points", n}, {"cores", r.cores}, {"same_csv", r.same}};
            o["seconds"] = std::isnan(r.seconds) ? nlohmann::json() : nlohmann::json(r.seconds);
            o["points_per_second"] = std::isnan(r.seconds) ? nlohmann::json() : nlohmann::json(n / r.seconds);
            o["ns_per_point"] = std::isnan(r.seconds) ? nlohmann::json() : nlohmann::json(1e9 * r.seconds / n);
            if (!r.note.empty()) o["note"] = r.note;
            j["rows"].push_back(o);
        }
        std::printf("%s\n", j.dump(1).c_str());
        return 0;
    }
    std::printf(
        "sweep of jaeger2002_fem.scene: R x friction, %ld points, step 5, force, tforce, peak_pressure,\n"
        "max_von_mises; %s\n",
        n, machine().c_str());
    std::printf("%-24s %6s %10s %12s %10s %10s\n", "", "cores", "seconds", "points/s", "vs 1 core", "same CSV");
    for (const SweepRun& r : runs) {
        if (std::isnan(r.seconds)) {
            std::printf("%-24s %6u  did not run: %s\n", r.name.c_str(), r.cores, r.note.c_str());
            continue;
        }
        std::printf("%-24s %6u %10.2f %12.1f %10.2f %10s\n", r.name.c_str(), r.cores, r.seconds, n / r.seconds,
                    runs[0].seconds / r.seconds, r.same ? "yes" : "NO");
    }
    return 0;
}

}  // namespace bench
