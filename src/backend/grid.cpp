#include "punchline/grid.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

#include "punchline/errors.hpp"

namespace punchline {

namespace {

// Starts threads until `count` exist or the system refuses one (std::system_error: no memory for
// its stack, a limit on processes). The ranges are claimed as they go, so any number is right.
void start_threads(std::vector<std::thread>& threads, size_t count, const std::function<std::thread()>& start) {
    try {
        threads.reserve(count);  // push_back cannot throw after a thread has started
        while (threads.size() < count) threads.push_back(start());
    } catch (const std::system_error&) {
    } catch (const std::bad_alloc&) {}
}

// Worker threads kept from one parallel_ranges call to the next. A new thread first touches its
// stack, where the routes keep their chunks (about 100 KiB): on this project's 2-core VM 24 page
// faults and the clone cost 290 us a call, a tenth of a 1e6-point pressure line on two cores, and
// made a 1e5-point line slower on two cores than on one.
class Pool {
public:
    ~Pool() {
        {
            const std::lock_guard<std::mutex> lock(m_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    // job() on `extra` workers (as many as start) and on the caller; returns once all are done. False, and
    // nothing run, where the pool is taken (a call from a worker, or from another thread meanwhile):
    // the caller then starts threads of its own. `job` must not throw.
    bool run(unsigned extra, const std::function<void()>& job) {
        if (in_worker() || busy_.exchange(true)) return false;
        {
            std::unique_lock<std::mutex> lock(m_);
            start_threads(workers_, extra, [this] { return std::thread([this] { loop(); }); });
            const unsigned usable = std::min<unsigned>(extra, unsigned(workers_.size()));
            job_ = &job, wanted_ = usable, taken_ = 0, running_ = usable, ++generation_;
        }
        wake_.notify_all();
        job();
        std::unique_lock<std::mutex> lock(m_);
        done_.wait(lock, [&] { return running_ == 0; });
        job_ = nullptr;
        busy_ = false;
        return true;
    }

private:
    static bool& in_worker() {
        thread_local bool worker = false;
        return worker;
    }
    void loop() {
        in_worker() = true;
        std::uint64_t seen = 0;
        std::unique_lock<std::mutex> lock(m_);
        for (;;) {
            wake_.wait(lock, [&] { return stop_ || (generation_ != seen && taken_ < wanted_); });
            if (stop_) return;
            seen = generation_, ++taken_;
            const std::function<void()>* job = job_;
            lock.unlock();
            (*job)();
            lock.lock();
            if (--running_ == 0) done_.notify_all();
        }
    }
    std::mutex m_;
    std::condition_variable wake_, done_;
    std::vector<std::thread> workers_;
    const std::function<void()>* job_ = nullptr;
    unsigned wanted_ = 0, taken_ = 0, running_ = 0;
    std::uint64_t generation_ = 0;
    bool stop_ = false;
    std::atomic<bool> busy_{false};
};

Pool& pool() {
    static Pool p;
    return p;
}

}  // namespace

void parallel_for(Eigen::Index n, const std::function<void(Eigen::Index)>& f, unsigned threads,
                  const std::string& label) {
    parallel_ranges(
        n,
        [&](Eigen::Index begin, Eigen::Index end) {
            for (Eigen::Index i = begin; i < end; ++i) f(i);
        },
        threads, label);
}

unsigned hardware_threads() {
    static const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());  // reads /sys: once
    return hardware;
}

void parallel_ranges(Eigen::Index n, const std::function<void(Eigen::Index, Eigen::Index)>& f, unsigned threads,
                     const std::string& label, Eigen::Index grain) {
    if (n <= 0) return;
    if (threads == 0) threads = hardware_threads();
    // at least `grain`, and about 64 ranges a thread where the shares of what is left are small
    const Eigen::Index least = std::max<Eigen::Index>({1, grain, std::min<Eigen::Index>(4096, n / (64 * threads) + 1)});
    if (n < 2 * least) {
        check_interrupt();
        return f(0, n);
    }
    threads = static_cast<unsigned>(std::min<Eigen::Index>(threads, n / least));
    const bool bar = !label.empty() && ::isatty(STDERR_FILENO) && n >= 10000;
    std::atomic<Eigen::Index> next{0}, done{0};
    // the next range [start, end): a share of what is left, the rest where less than 2 least would remain
    auto claim = [&](Eigen::Index& start, Eigen::Index& end) {
        Eigen::Index s = next.load();
        do {
            if (s >= n) return false;
            const Eigen::Index left = n - s;
            const Eigen::Index size = std::clamp<Eigen::Index>(left / (2 * threads), least, 64 * least);
            end = left - size < least ? n : s + size;
        } while (!next.compare_exchange_weak(s, end));
        start = s;
        return true;
    };
    std::exception_ptr failure;
    std::mutex m;
    auto work = [&] {
        try {
            for (Eigen::Index start, end; claim(start, end);) {
                check_interrupt();
                f(start, end);
                done += end - start;
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(m);
            if (!failure) failure = std::current_exception();
            next = n;  // stop the others
        }
    };
    const std::function<void()> job = work;
    auto all = [&] {  // the pool's workers, or threads of this call's own where it is taken
        if (threads > 1 && pool().run(threads - 1, job)) return;  // (one thread: no need to hold it)
        std::vector<std::thread> own;
        start_threads(own, threads - 1, [&] { return std::thread(work); });
        work();
        for (auto& t : own) t.join();
    };
    if (bar) {
        std::thread progress([&] {
            while (done < n && !failure) {
                const int pct = static_cast<int>(100 * done / n);
                std::fprintf(stderr, "\r%s [%-50s] %3d%%", label.c_str(), std::string(pct / 2, '#').c_str(), pct);
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
            }
            std::fprintf(stderr, "\r%s [%-50s] 100%%\n", label.c_str(), std::string(50, '#').c_str());
        });
        all();
        progress.join();
    } else {
        all();
    }
    if (failure) std::rethrow_exception(failure);
}

Progress::Progress(std::string label, long total)
    : label_(std::move(label)),
      total_(total),
      shown_(::isatty(STDERR_FILENO) && total > 0 && !label_.empty()),
      last_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
    if (shown_ && done_ > 0) {
        draw(total_);
        std::fprintf(stderr, "\n");
    }
}

void Progress::tick(long steps) {
    check_interrupt();  // a step is a point or more of exact work: where a stop can be taken
    done_ += steps;
    if (!shown_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    draw(done_);
}

void Progress::draw(long done) const {
    const int pct = static_cast<int>(100 * std::min(done, total_) / total_);
    std::fprintf(stderr, "\r%s [%-50s] %3d%%", label_.c_str(), std::string(size_t(pct / 2), '#').c_str(), pct);
}

}  // namespace punchline
