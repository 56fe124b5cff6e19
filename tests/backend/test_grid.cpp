// parallel_ranges: every index once, guided ranges of at least the grain, one range on the
// calling thread, a worker's exception rethrown on the caller; its kept workers reused from call to
// call, and calls nested in a range or made from two threads at once still right; threads the
// system refuses to start leave the ranges to those there are.
#include <doctest/doctest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "punchline/grid.hpp"

using punchline::parallel_ranges;

namespace {

struct Ranges {
    std::vector<std::pair<Eigen::Index, Eigen::Index>> calls;
    std::vector<std::thread::id> threads;
};

Ranges split(Eigen::Index n, unsigned threads, Eigen::Index grain) {
    Ranges r;
    std::mutex m;
    parallel_ranges(
        n,
        [&](Eigen::Index b, Eigen::Index e) {
            const std::lock_guard<std::mutex> lock(m);
            r.calls.push_back({b, e});
            r.threads.push_back(std::this_thread::get_id());
        },
        threads, "", grain);
    std::sort(r.calls.begin(), r.calls.end());
    return r;
}

}  // namespace

TEST_CASE("parallel_ranges covers [0, n) once, in guided ranges of at least the grain") {
    for (const Eigen::Index n : {1L, 7L, 255L, 256L, 511L, 512L, 1000L, 4097L, 100000L, 1234567L})
        for (const unsigned threads : {1u, 2u, 8u})
            for (const Eigen::Index grain : {Eigen::Index(1), punchline::points_per_block}) {
                CAPTURE(n);
                CAPTURE(threads);
                CAPTURE(grain);
                const Ranges r = split(n, threads, grain);
                Eigen::Index next = 0;
                const Eigen::Index least = std::max<Eigen::Index>(grain, 4096);
                for (size_t i = 0; i < r.calls.size(); ++i) {
                    const auto [b, e] = r.calls[i];
                    CHECK(b == next);
                    CHECK(e > b);
                    CHECK(e - b >= std::min(grain, n));
                    CHECK(e - b <= 64 * least);
                    // shares of what is left: shrinking, the last under twice the least size
                    if (i > 0 && i + 1 < r.calls.size()) CHECK(e - b <= r.calls[i - 1].second - r.calls[i - 1].first);
                    if (i > 0 && i + 1 == r.calls.size()) CHECK(e - b < 2 * least);
                    next = e;
                }
                // long stretches first: a large n begins with ranges far above the least size
                if (n == 1234567 && threads == 2) CHECK(r.calls[0].second >= 16 * 4096);
                CHECK(next == n);
                if (n < 2 * grain) {  // one range: on the caller, no thread started
                    CHECK(r.calls.size() == 1);
                    CHECK(r.threads[0] == std::this_thread::get_id());
                }
            }
    CHECK(split(0, 2, 1).calls.empty());
}

TEST_CASE("parallel_ranges rethrows a range's exception on the caller") {
    for (const Eigen::Index n : {10L, 100000L})
        CHECK_THROWS_AS(parallel_ranges(
                            n,
                            [](Eigen::Index b, Eigen::Index) {
                                if (b == 0) throw std::runtime_error("range 0");
                            },
                            2, "", punchline::points_per_block),
                        std::runtime_error);
}

TEST_CASE("parallel_ranges keeps its workers between calls; nested and concurrent calls start their own") {
    const std::thread::id caller = std::this_thread::get_id();
    // a thread's own record of the call it last ran a range of: a thread started for one call
    // has none from an earlier one (a thread id alone could be reused by the system)
    static thread_local int last_call = -1;
    std::atomic<int> reused{0};
    for (int call = 0; call < 20; ++call)
        parallel_ranges(
            1000000,
            [&](Eigen::Index, Eigen::Index) {
                std::this_thread::sleep_for(std::chrono::microseconds(200));  // long enough for both to take some
                if (std::this_thread::get_id() != caller && last_call >= 0 && last_call < call) ++reused;
                last_call = call;
            },
            2, "", 1);
    CHECK(reused > 0);
    // a call inside a range (on a worker, or on the caller while the pool runs it) and two callers
    // at once: each point summed once
    std::atomic<long> total{0};
    auto nested = [&] {
        parallel_ranges(
            64,
            [&](Eigen::Index b, Eigen::Index e) {
                for (Eigen::Index i = b; i < e; ++i)
                    parallel_ranges(
                        20000, [&](Eigen::Index c, Eigen::Index d) { total += d - c; }, 2, "", 1);
            },
            2, "", 1);
    };
    std::thread other(nested);
    nested();
    other.join();
    CHECK(total == 2 * 64 * 20000L);
}

// The child half of the next case, in a process of its own (PUNCHLINE_GRID_CHILD set; elsewhere it
// does nothing). Its address space is limited to what it maps plus two and a half thread stacks
// (glibc's default stack is RLIMIT_STACK's size; taken as 2 MiB where that is unlimited, so that
// a larger default starts fewer), so that at most two more threads start. Calls from the pool's
// owner, from a worker and from the caller while the pool is taken then run on the threads there
// are, each index once.
TEST_CASE("parallel_ranges child: threads the system refuses") {
    if (!std::getenv("PUNCHLINE_GRID_CHILD")) return;
    rlimit st{};
    REQUIRE(::getrlimit(RLIMIT_STACK, &st) == 0);
    const rlim_t stack = st.rlim_cur == RLIM_INFINITY ? rlim_t(2) << 20 : st.rlim_cur;
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const rlim_t limit = rlim_t(pages) * rlim_t(::sysconf(_SC_PAGESIZE)) + 2 * stack + stack / 2;
    const rlimit as{limit, limit};
    REQUIRE(::setrlimit(RLIMIT_AS, &as) == 0);
    const Eigen::Index n = 200000;
    std::vector<std::atomic<int>> seen(static_cast<size_t>(n));
    std::atomic<int> active{0}, most{0};  // threads in a range at once: the caller and two more at most
    auto mark = [&](Eigen::Index b, Eigen::Index e) {
        const int now = ++active;
        for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {}
        for (Eigen::Index i = b; i < e; ++i) ++seen[static_cast<size_t>(i)];
        --active;
    };
    parallel_ranges(n, mark, 8, "", 1);  // the pool: starts what it can
    parallel_ranges(n, mark, 8, "", 1);  // and again: its workers, and no more
    std::atomic<int> inner{0};
    parallel_ranges(  // from a worker and from the caller while the pool is taken: own threads
        64, [&](Eigen::Index, Eigen::Index) { ++inner, parallel_ranges(n, mark, 8, "", 1); }, 8, "", 1);
    for (const std::atomic<int>& k : seen) REQUIRE(k == 2 + inner);
    CHECK(most <= 3);  // the limit held
    CHECK(inner > 0);
}

TEST_CASE("parallel_ranges runs on the threads there are when the system refuses more") {
    if (std::getenv("PUNCHLINE_GRID_CHILD")) return;
    char* argv[] = {const_cast<char*>("test"), const_cast<char*>("-tc=parallel_ranges child*"), nullptr};
    std::vector<std::string> env = {"PUNCHLINE_GRID_CHILD=1"};
    for (char** e = environ; *e; ++e) env.push_back(*e);
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t pid = 0;
    REQUIRE(::posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, envp.data()) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
}
