#pragma once
// The MPI job a process belongs to: the one place granflow calls MPI. Built without MPI
// (GRANFLOW_MPI=OFF, or libopenmpi-dev absent) every process is a world of one rank.
//
// MPI is initialised only when an MPI launcher started the process (mpirun, mpiexec or srun
// set OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK), never for a plain `granflow ...`, so the
// serial tool needs no MPI runtime at all. Only the thread that made the world calls MPI
// (MPI_THREAD_FUNNELED); the messages are single integers, polled, so that a rank waiting for
// work sleeps instead of spinning a core in a blocking receive.
#include <optional>
#include <string>

namespace granflow::app {

class MpiWorld {
 public:
  /// Joins the MPI job when launched by an MPI launcher; a world of one otherwise. Throws
  /// InputError when launched with more than one rank by a granflow built without MPI.
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  /// The host this rank runs on (MPI_Get_processor_name; gethostname without MPI).
  const std::string& host() const { return host_; }

  struct Message {
    int from = 0, tag = 0, value = 0;
  };
  /// Sends one integer (the message is small: MPI buffers it and returns).
  void send(int to, int tag, int value) const;
  /// A message for this rank, if one has arrived (never blocks).
  std::optional<Message> poll() const;

  /// Was this granflow built with MPI?
  static bool built();

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
  std::string host_;
};

}  // namespace granflow::app
