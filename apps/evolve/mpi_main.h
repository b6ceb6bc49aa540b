// apps/evolve/mpi_main.h: evolve started by mpirun or srun (built with LE_WITH_MPI).
#pragma once

namespace evolve {

/// Every rank parses the same command line; rank 0 prepares the job, plans it (cluster::Coordinator) and
/// writes the manifest and summary; the other ranks serve it (cluster::serveJob). Returns the exit status,
/// the same on every rank.
int mpiMain(int argc, char** argv);

}  // namespace evolve
