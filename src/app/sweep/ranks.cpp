#include "ranks.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "../launcher.hpp"

#if VIPRO_HAVE_MPI
#include <mpi.h>
#endif

namespace vipro::app::sweep {

#if VIPRO_HAVE_MPI
namespace {

// A rank whose launcher is gone (mpirun aborts at a second Ctrl-C, and exits at once) is sent
// SIGTERM, which stops it as a Ctrl-C does (its outputs as they were): without this it ran on
// alone and could replace the outputs after mpirun had already returned.
// Its output then goes to a closed pipe: a write that fails (EPIPE) rather than SIGPIPE, which
// would kill it before it removes its staging folder.
void stop_with_launcher() {
  std::signal(SIGPIPE, SIG_IGN);
  const pid_t launcher = getppid();
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != launcher) std::raise(SIGTERM);  // gone already, before the request took
}

}  // namespace
#endif

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
#if VIPRO_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &ranks_.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_.size);
  ranks_.mpi = ranks_.size > 1;
  initialised_ = true;
  stop_with_launcher();
#else
  std::fprintf(stderr, "warning: launched by MPI, but this vipro was built without MPI (VIPRO_WITH_MPI): "
                       "every process runs the whole sweep\n");
#endif
}

MpiSession::~MpiSession() {
#if VIPRO_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
}

}  // namespace vipro::app::sweep
