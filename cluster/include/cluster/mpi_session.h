// cluster/mpi_session.h: MPI for the life of one object: initialisation, the job's communicator, agreement.
#pragma once

#include <string>

#include <mpi.h>

namespace cluster {

/// True when an MPI launcher started this process (mpirun/mpiexec or srun: Open MPI, PMIx or PMI variables
/// are set). evolve initialises MPI only then, so a plain `evolve` never touches MPI.
bool launchedByMpi();

/// MPI_Init_thread (MPI_THREAD_FUNNELED: only the thread that made the session calls MPI; worker threads
/// never do) and MPI_Finalize. One per process. Communicates on a duplicate of MPI_COMM_WORLD.
class MpiSession {
public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    int rank() const { return m_rank; }
    int size() const { return m_size; }            ///< ranks in the job
    int localSize() const { return m_localSize; }  ///< ranks on this node (shared-memory group)
    MPI_Comm comm() const { return m_comm; }
    /// Prints nothing; ends every rank of the job with `status` (MPI_Abort).
    [[noreturn]] void abort(int status) const;

    /// Collective. Every rank passes a description of its build (version, commit, type sizes); returns ""
    /// if all equal rank 0's, else (on every rank) "rank K runs <its> but rank 0 runs <rank 0's>".
    std::string disagreement(const std::string& fingerprint) const;

private:
    MPI_Comm m_comm = MPI_COMM_NULL;
    int m_rank = 0;
    int m_size = 1;
    int m_localSize = 1;
};

/// Describes this build for MpiSession::disagreement: `build` (the app's version and commit) plus the byte
/// order and the sizes of the types that travel as raw bytes.
std::string buildFingerprint(const std::string& build);

/// From now on SIGTERM (what the MPI launcher sends the surviving ranks when one dies, and what a cancelled
/// Slurm job gets) first writes `message` to stderr, then ends the process as SIGTERM would. Call again to
/// change the message. The only process-wide state of the project: a signal handler can reach no other.
void sayOnTermination(const std::string& message);

/// Collective helpers on the session's communicator, from rank 0 (`root`) to all.
void broadcast(const MpiSession& session, std::string& text);
void broadcast(const MpiSession& session, long long& value);

}  // namespace cluster
