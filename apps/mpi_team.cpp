// apps/mpi_team.cpp: see mpi_team.hpp. Built with MPI when CMake finds it (ORBMAINT_WITH_MPI).
#include "mpi_team.hpp"

#include <cstdlib>
#include <initializer_list>
#include <string>

#include "orbmaint/leo/problem.hpp"

#if ORBMAINT_WITH_MPI
// The C API only: no C++ bindings (which would need their own library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace orbmaint::cli {

namespace {

// The launcher's rank and size variables (OpenMPI, then PMIx and PMI as other launchers set them).
int env_int(std::initializer_list<const char*> names, int fallback) {
  for (const char* n : names)
    if (const char* v = std::getenv(n)) return std::atoi(v);
  return fallback;
}
int launcher_rank() { return env_int({"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}, 0); }
int launcher_size() { return env_int({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}, 1); }

#if ORBMAINT_WITH_MPI
class MpiTeam final : public sweep::Team {
 public:
  MpiTeam() {
    int provided = 0;
    // Only the main thread calls MPI (the OpenMP workers never do).
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiTeam() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void send(int to, int tag, const std::string& bytes) override {
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
  }
  bool poll(int from, int& sender, int& tag, std::string& bytes) override {
    // (MPI_Recv would spin a core while it waits: OpenMPI polls. Team::receive sleeps between polls.)
    MPI_Status st;
    int flag = 0;
    MPI_Iprobe(from < 0 ? MPI_ANY_SOURCE : from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    bytes.assign(static_cast<std::size_t>(count), '\0');
    MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    sender = st.MPI_SOURCE;
    tag = st.MPI_TAG;
    return true;
  }
  int broadcast(int value) override {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
  }

 private:
  int rank_ = 0, size_ = 1;
};
#endif

}  // namespace

bool secondary_rank() { return launcher_rank() != 0; }
bool several_ranks() { return launcher_size() > 1; }

std::unique_ptr<sweep::Team> join_mpi_job() {
  if (launcher_size() <= 1) return nullptr;
#if ORBMAINT_WITH_MPI
  return std::make_unique<MpiTeam>();
#else
  throw leo::InvalidInput("mpi",
                          "this orbmaint was built without MPI: run it as one process, or rebuild it "
                          "with MPI (libopenmpi-dev) to share a catalogue across ranks");
#endif
}

}  // namespace orbmaint::cli
