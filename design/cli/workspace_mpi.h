#pragma once
// `mpirun -np K cdpm-design synthesize --region ...` (docs/cluster.md): the workspace synthesis'
// chains handed out by rank 0 to the ranks as they free up, their results gathered on every rank.
// The MPI calls are all in workspace_mpi.cc, built with CDPM_MPI; without MPI,
// workspace_mpi_none.cc stands in, so nothing else depends on MPI.
#include <memory>

#include "cdpm/design/workspace_distribution.h"

namespace cdpm::cli {

// Whether an MPI launcher started this process (Open MPI's mpirun or a PMIx/PMI launcher such as
// Slurm's srun set their variables in the environment).
bool StartedByMpiLauncher();

// Joins the MPI world; the distribution's destructor leaves it (MPI_Finalize). Rank 0 hands out
// the chains in the order of the stage and also solves chains itself on a second thread. Throws
// InputError when this build has no MPI (CDPM_MPI=OFF).
std::unique_ptr<WorkspaceDistribution> JoinMpiWorld();

// Ends every rank of the run with `code` (MPI_Abort); for a failure the other ranks cannot see.
[[noreturn]] void AbortMpiWorld(int code);

}  // namespace cdpm::cli
