// Evaluation of a point function over many points on all cores, with a progress bar when stderr
// is a terminal (quiet otherwise).
#pragma once

#include <Eigen/Core>

#include <chrono>
#include <functional>
#include <string>

namespace punchline {

// The hardware threads of this machine (read once).
unsigned hardware_threads();

// out(i) = f(i) for i in [0, n), split over `threads` workers (0: all hardware threads).
// f must be thread-safe (compiled kernels are: they are pure functions).
void parallel_for(Eigen::Index n, const std::function<void(Eigen::Index)>& f, unsigned threads = 0,
                  const std::string& label = "");

// The fewest points worth a block kernel's call: its set-up (per contact length) is then a small
// part of the call, and the points fill its SIMD lanes. Fewer points than two such blocks are one
// call on the calling thread: starting a thread costs more than they do.
constexpr Eigen::Index points_per_block = 256;

// f(begin, end) over consecutive ranges covering [0, n), on `threads` workers (0: all hardware
// threads). Guided: each range is a share of what is left, (n - begin) / (2 threads), between a
// least size (grain <= least <= max(grain, 4096)) and 64 times it, the last with the remainder
// (under 2 least); so a worker streams through long stretches of memory (two cores taking turns
// at 4096-point ranges ran a pressure line at 1.6x one core, these ranges at 1.8x) and the short
// ranges at the end balance the load. Where there is one range, on the calling thread. For block
// kernels: grain = points_per_block. The workers are kept from call to call (a 1e5-point pressure
// line was slower on two cores than on one while each call started a thread: 1.7x now); a call
// nested in a range, or made while another thread's call holds them, starts threads of its own.
void parallel_ranges(Eigen::Index n, const std::function<void(Eigen::Index, Eigen::Index)>& f, unsigned threads = 0,
                     const std::string& label = "", Eigen::Index grain = 1);

// A progress bar on stderr for work done one step at a time on this thread (the exact backend,
// which is not thread-safe): drawn only when stderr is a terminal, at most every 200 ms, and
// finished on destruction.
class Progress {
public:
    Progress(std::string label, long total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    void tick(long steps = 1);

private:
    void draw(long done) const;
    std::string label_;
    long total_, done_ = 0;
    bool shown_;
    std::chrono::steady_clock::time_point last_;
};

}  // namespace punchline
