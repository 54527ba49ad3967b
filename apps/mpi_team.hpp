// apps/mpi_team.hpp: the MPI ranks of an `mpirun ... orbmaint catalogue` job as a sweep::Team.
#pragma once

#include <memory>

#include "orbmaint/io/team.hpp"

namespace orbmaint::cli {

// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMIx) as a rank
// other than 0: such a rank prints nothing, rank 0 reports for the job.
bool secondary_rank();
// Whether this process is one of several ranks started by an MPI launcher.
bool several_ranks();

// The job's ranks, MPI initialised (and finalised when the team goes), if this process was started
// by an MPI launcher with more than one rank; nullptr otherwise. A build without MPI started as
// several ranks is refused (InvalidInput), since each rank would compute the whole catalogue.
std::unique_ptr<sweep::Team> join_mpi_job();

}  // namespace orbmaint::cli
