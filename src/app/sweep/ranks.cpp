#include "ranks.hpp"

#include <cstdio>

#include "../launcher.hpp"

#if VIPRO_HAVE_MPI
#include <mpi.h>
#endif

namespace vipro::app::sweep {

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
#if VIPRO_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &ranks_.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_.size);
  ranks_.mpi = ranks_.size > 1;
  initialised_ = true;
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
