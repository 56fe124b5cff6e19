// `punchline sweep` under mpirun (sweep_mpi.hpp).
#include "sweep_mpi.hpp"

#include <cstdlib>
#include <cstring>

#include "punchline/errors.hpp"
#include "punchline/grid.hpp"

#ifdef PUNCHLINE_MPI
#include <mpi.h>
#endif

namespace punchline::cli {

Schedule parse_schedule(const std::string& text) {
    if (text == "blocks") return Schedule::blocks;
    if (text == "queue") return Schedule::queue;
    throw UsageError("--schedule must be 'blocks' or 'queue', not '" + text + "'");
}

#ifndef PUNCHLINE_MPI

bool launched_by_mpi() { return false; }
MpiSession::MpiSession() { throw UsageError("this punchline was built without MPI (meson option mpi)"); }
MpiSession::~MpiSession() = default;
int MpiSession::from_rank0(int value) const { return value; }
std::vector<SweepRow> MpiSession::run(Sweep&, Schedule) const { return {}; }

#else

namespace {

constexpr int rows_tag = 7;

int env_int(const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::atoi(v) : fallback;
}

// Rows with their point numbers as bytes: per row the number, `width` doubles, the reason's length
// and its bytes.
void pack(std::vector<char>& out, std::size_t point, const SweepRow& row) {
    auto put = [&](const void* p, std::size_t n) {
        out.insert(out.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
    };
    const std::uint64_t index = point, length = row.admissible.size();
    put(&index, sizeof index);
    put(row.values.data(), row.values.size() * sizeof(double));
    put(&length, sizeof length);
    put(row.admissible.data(), row.admissible.size());
}

void unpack(const std::vector<char>& in, std::size_t width, std::vector<SweepRow>& rows) {
    std::size_t at = 0;
    auto get = [&](void* p, std::size_t n) {
        std::memcpy(p, in.data() + at, n);
        at += n;
    };
    while (at < in.size()) {
        std::uint64_t index = 0, length = 0;
        get(&index, sizeof index);
        SweepRow& row = rows.at(index);
        row.values.resize(width);
        get(row.values.data(), width * sizeof(double));
        get(&length, sizeof length);
        row.admissible.assign(in.data() + at, length);
        at += length;
    }
}

// This rank's points: its block, or chunks from the counter on rank 0 until it passes the end.
template <class Work>
void for_my_points(const MpiSession& s, Schedule schedule, std::size_t n, unsigned threads_per_rank, const Work& work) {
    if (schedule == Schedule::blocks) {
        const std::size_t r = std::size_t(s.rank()), k = std::size_t(s.size());
        work(n * r / k, n * (r + 1) / k);
        return;
    }
    // chunks of a few points: small enough to even out, large enough that a fetch is rare. The
    // counter's requests progress only while rank 0 is inside MPI (passive target over the network),
    // so rank 0 takes a point a thread at a time, and the others wait at most that long.
    const std::size_t threads = std::max(1u, threads_per_rank);
    const long chunk = static_cast<long>(
        s.rank() == 0 ? threads : std::max(threads, std::min<std::size_t>(16, n / (8 * std::size_t(s.size())))));
    long counter = 0;
    MPI_Win win;
    MPI_Win_create(s.rank() == 0 ? &counter : nullptr, s.rank() == 0 ? sizeof counter : 0, sizeof counter,
                   MPI_INFO_NULL, MPI_COMM_WORLD, &win);
    for (;;) {
        long first = 0;
        MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
        MPI_Fetch_and_op(&chunk, &first, MPI_LONG, 0, 0, MPI_SUM, win);
        MPI_Win_unlock(0, win);
        if (std::size_t(first) >= n) break;
        work(std::size_t(first), std::min(n, std::size_t(first + chunk)));
    }
    MPI_Win_free(&win);
}

}  // namespace

bool launched_by_mpi() { return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK"); }

MpiSession::MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // threads, MPI on the main one
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    local_size_ = std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE", 1));
}

MpiSession::~MpiSession() { MPI_Finalize(); }

int MpiSession::from_rank0(int value) const {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
}

std::vector<SweepRow> MpiSession::run(Sweep& sweep, Schedule schedule) const {
    const std::size_t n = sweep.size(), width = sweep.value_columns().size();
    std::vector<char> mine;
    std::vector<SweepRow> rows(rank_ == 0 ? n : 0);
    std::unique_ptr<Progress> bar;
    if (rank_ == 0)  // rank 0's share
        bar = std::make_unique<Progress>("sweep, rank 0 of " + std::to_string(size_), long((n + size_ - 1) / size_));
    const unsigned threads = sweep.threads() ? sweep.threads() : hardware_threads();
    for_my_points(*this, schedule, n, threads, [&](std::size_t begin, std::size_t end) {
        const std::vector<SweepRow> part = sweep.run(begin, end, bar.get());
        for (std::size_t i = 0; i < part.size(); ++i) {
            if (rank_ == 0) rows[begin + i] = part[i];
            else pack(mine, begin + i, part[i]);
        }
    });
    if (rank_ != 0) {
        MPI_Send(mine.data(), static_cast<int>(mine.size()), MPI_CHAR, 0, rows_tag, MPI_COMM_WORLD);
        return {};
    }
    for (int r = 1; r < size_; ++r) {
        MPI_Status status;
        MPI_Probe(MPI_ANY_SOURCE, rows_tag, MPI_COMM_WORLD, &status);
        int count = 0;
        MPI_Get_count(&status, MPI_CHAR, &count);
        std::vector<char> part(static_cast<std::size_t>(count));
        MPI_Recv(part.data(), count, MPI_CHAR, status.MPI_SOURCE, rows_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        unpack(part, width, rows);
    }
    return rows;
}

#endif

}  // namespace punchline::cli
