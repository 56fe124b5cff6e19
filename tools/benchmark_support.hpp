// What the benchmark's parts share (tools/benchmark.cpp, tools/benchmark_trade.cpp): medians of
// repeated runs (the machines are shared and noisy), the machine's name, exact doubles.
#pragma once

#include <cln/cln.h>
#include <ginac/ginac.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "punchline/codegen.hpp"
#include "punchline/output.hpp"

namespace bench {

// the median wall time of calls of f, in seconds: at least `runs` calls, and more (up to 201) until
// a quarter of a second has passed, so that a row of a few milliseconds is the median of many runs
// (one slow run of five, a neighbour's burst, moved such a row by 10%)
inline double median_seconds(const std::function<void()>& f, int runs = 5) {
    using Clock = std::chrono::steady_clock;
    std::vector<double> t;
    double total = 0;
    while (int(t.size()) < runs || (total < 0.25 && t.size() < 201)) {
        const auto t0 = Clock::now();
        f();
        t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        total += t.back();
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

// The text of DIR/NAME, an input from PROFILES_DIR (`what`: "profile", "scene"); an error naming the
// path when it cannot be read, before anything is measured or written
inline std::string input_text(const std::string& dir, const std::string& name, const std::string& what) {
    const std::filesystem::path path = std::filesystem::path(dir) / name;
    std::error_code ec;
    if (!std::ifstream(path) || std::filesystem::is_directory(path, ec))
        throw std::runtime_error("cannot open " + what + " '" + path.string() + "'");
    return punchline::read_text(path);
}

// the double v as an exact number: every backend evaluates the same point
inline GiNaC::numeric exact_double(double v) { return GiNaC::numeric(cln::rational(cln::cl_DF(v))); }

// the processor's model and the SIMD set the kernels run in
inline std::string machine() {
    std::ifstream cpu("/proc/cpuinfo");
    std::string line, model = "unknown";
    while (std::getline(cpu, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    const std::string isa = punchline::simd_isa().name;
    return model + " (" +
           (isa.empty()       ? "baseline SIMD"
            : isa == "avx512" ? "AVX-512"
            : isa == "avx2"   ? "AVX2"
                              : isa) +
           ")";
}

// The speed-accuracy trade (punchline-benchmark --trade): a table on stdout (or JSON), the figure
// and its data in the folder `out`.
int trade(const std::string& profiles_dir, const std::string& out, bool json);
// `--sweep [POINTS]`: a parameter study of the paper's scene on 1 core, all cores and 2 MPI ranks
// (benchmark_sweep.cpp).
int sweep_benchmark(const std::string& profiles_dir, long points, bool json);

}  // namespace bench
