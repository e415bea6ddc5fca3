#pragma once
// What an MPI launcher (mpirun, srun) tells the processes it starts, read from the environment
// before MPI is initialised: whether one did, how many were started and which one this is.
// `vipro run` and `vipro sweep` join MPI when one did (sweep/ranks.cpp); the commands that run in
// one process refuse a launch over several, which would do the same work in each (the same table
// printed, the same files written, N times).

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

namespace vipro::app {

namespace detail {
inline std::optional<std::int64_t> whole_number_in(const char* variable) {
  const char* text = std::getenv(variable);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (*end != '\0' || v < 0) return std::nullopt;
  return v;
}
}  // namespace detail

// whether a launcher started this process (any of Open MPI's, PMI's, PMIx's or MPICH's variables)
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// the processes the launcher started (1 without one): Open MPI's, then PMI's (Slurm, MPICH)
inline std::int64_t launched_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const auto n = detail::whole_number_in(v)) return *n;
  return 1;
}

// this process's place among them (0 without a launcher)
inline std::int64_t launched_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK"})
    if (const auto r = detail::whole_number_in(v)) return *r;
  return 0;
}

}  // namespace vipro::app
