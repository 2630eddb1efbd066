#include "granflow/app/MpiWorld.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "granflow/app/InputError.hpp"

#ifdef GRANFLOW_HAVE_MPI
// The C API only: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace granflow::app {
namespace {

// The number of ranks an MPI launcher announced in the environment (0: not launched by one).
int launcherRanks() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})  // OpenMPI's mpirun; MPICH's and srun's PMI
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  if (std::getenv("PMIX_RANK")) return 1;  // srun --mpi=pmix: the size is MPI's to tell
  return 0;
}

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown host";
  return name;
}

}  // namespace

bool MpiWorld::built() {
#ifdef GRANFLOW_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() : host_(hostName()) {
  const int announced = launcherRanks();
  if (announced == 0) return;
#ifdef GRANFLOW_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  if (MPI_Get_processor_name(name, &length) == MPI_SUCCESS) host_.assign(name, static_cast<std::size_t>(length));
#else
  if (announced > 1)
    throw InputError("started by an MPI launcher with " + std::to_string(announced) +
                     " ranks, but this granflow was built without MPI: every rank would run the whole campaign. Install "
                     "libopenmpi-dev and rebuild (cmake -DGRANFLOW_MPI=ON), or run `granflow campaign run` without mpirun "
                     "(--jobs N uses the cores of one machine)");
#endif
}

MpiWorld::~MpiWorld() {
#ifdef GRANFLOW_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
}

void MpiWorld::send(int to, int tag, int value) const {
#ifdef GRANFLOW_HAVE_MPI
  if (initialised_) MPI_Send(&value, 1, MPI_INT, to, tag, MPI_COMM_WORLD);
#else
  (void)to, (void)tag, (void)value;
#endif
}

std::optional<MpiWorld::Message> MpiWorld::poll() const {
#ifdef GRANFLOW_HAVE_MPI
  if (!initialised_) return std::nullopt;
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
  if (!arrived) return std::nullopt;
  Message m;
  MPI_Recv(&m.value, 1, MPI_INT, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  m.from = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  return m;
#else
  return std::nullopt;
#endif
}

}  // namespace granflow::app
