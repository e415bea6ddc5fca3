#pragma once
// vipro sweep over MPI: this process's place in a launch (mpirun, srun), and which runs it computes.
// Runs are dealt to ranks in blocks of `block`, round robin, from the first run not yet done.

#include <cstdint>

namespace vipro::app::sweep {

struct Ranks {
  int rank = 0, size = 1;
  bool mpi = false;
};

struct Dealing {
  static constexpr std::int64_t block = 16;
  std::int64_t start = 0;  // the first run to compute (after a resume)
  Ranks ranks;
  int owner(std::int64_t run) const { return static_cast<int>(((run - start) / block) % ranks.size); }
  // this rank's p-th run
  std::int64_t owned(std::int64_t p) const {
    const std::int64_t b = p / block;
    return start + (b * ranks.size + ranks.rank) * block + p % block;
  }
  // how many of the runs start..runs-1 are this rank's: blocks b go to rank b % size, and the
  // last, partial block holds (runs - start) % block runs
  std::int64_t owned_count(std::int64_t runs) const {
    if (runs <= start) return 0;
    const std::int64_t blocks = (runs - start) / block, tail = (runs - start) % block;
    const std::int64_t rest = blocks % ranks.size;  // full blocks past the last full round
    return blocks / ranks.size * block + (ranks.rank < rest ? block : ranks.rank == rest ? tail : 0);
  }
};

// MPI_Init when launched by MPI (and built with it), MPI_Finalize on destruction
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  const Ranks& ranks() const { return ranks_; }

 private:
  Ranks ranks_;
  bool initialised_ = false;
};

}  // namespace vipro::app::sweep
