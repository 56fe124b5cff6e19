// `punchline sweep` under mpirun (built where OpenMPI is found, meson option `mpi`): the points split
// over the ranks, every row sent to rank 0, which writes the one result. Without MPI these are
// stubs: launched_by_mpi() is false.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "punchline/sweep.hpp"

namespace punchline::cli {

// Whether this process was started by mpirun (OpenMPI's or PMIx's environment) and punchline has MPI.
bool launched_by_mpi();

// How the points go to the ranks: contiguous blocks, or chunks taken from a shared counter (a work
// queue: MPI's one-sided fetch-and-add on rank 0) as each rank finishes its last.
enum class Schedule { blocks, queue };
Schedule parse_schedule(const std::string& text);  // "blocks" or "queue"; UsageError otherwise

// MPI_Init to MPI_Finalize.
class MpiSession {
public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    int rank() const { return rank_; }
    int size() const { return size_; }
    int local_size() const { return local_size_; }  // ranks on this machine
    int from_rank0(int value) const;                // rank 0's `value`, on every rank (a broadcast)

    // Every point of `sweep` over the ranks: rank 0 gets every row in order, the others none.
    std::vector<SweepRow> run(Sweep& sweep, Schedule schedule) const;

private:
    int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace punchline::cli
