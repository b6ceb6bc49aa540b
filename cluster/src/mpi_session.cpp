// cluster/src/mpi_session.cpp: MPI initialisation, launcher detection and build agreement.
#include "cluster/mpi_session.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "common/error.h"
#include "evolution/task.h"

namespace cluster {

namespace {

// Written by sayOnTermination before the handler is installed, read only by the handler.
char g_terminationMessage[4096];
std::size_t g_terminationLength = 0;

extern "C" void onTermination(int signal)
{
    // Async-signal-safe only: write, signal, raise.
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, g_terminationMessage, g_terminationLength);
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

}  // namespace

void sayOnTermination(const std::string& message)
{
    std::signal(SIGTERM, SIG_DFL);
    g_terminationLength = std::min(message.size(), sizeof g_terminationMessage);
    std::memcpy(g_terminationMessage, message.data(), g_terminationLength);
    std::signal(SIGTERM, onTermination);
}

bool launchedByMpi()
{
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(name) != nullptr) return true;
    return false;
}

MpiSession::MpiSession(int& argc, char**& argv)
{
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) {
        MPI_Finalize();
        throw common::Error("MPI: the library does not support MPI_THREAD_FUNNELED");
    }
    MPI_Comm_dup(MPI_COMM_WORLD, &m_comm);
    MPI_Comm_rank(m_comm, &m_rank);
    MPI_Comm_size(m_comm, &m_size);
    MPI_Comm local = MPI_COMM_NULL;
    MPI_Comm_split_type(m_comm, MPI_COMM_TYPE_SHARED, m_rank, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &m_localSize);
    MPI_Comm_free(&local);
}

MpiSession::~MpiSession()
{
    MPI_Comm_free(&m_comm);
    MPI_Finalize();
}

void MpiSession::abort(int status) const
{
    MPI_Abort(MPI_COMM_WORLD, status);
    std::_Exit(status);  // MPI_Abort does not return; this keeps [[noreturn]] honest
}

std::string MpiSession::disagreement(const std::string& fingerprint) const
{
    std::string root = fingerprint;
    broadcast(*this, root);
    // The lowest rank that differs, or m_size if none.
    const int mine = root == fingerprint ? m_size : m_rank;
    int first = m_size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, m_comm);
    if (first == m_size) return "";
    std::string theirs = m_rank == first ? fingerprint : std::string();
    // Rank `first` tells everyone what it runs.
    long long length = static_cast<long long>(theirs.size());
    MPI_Bcast(&length, 1, MPI_LONG_LONG, first, m_comm);
    theirs.resize(static_cast<std::size_t>(length));
    MPI_Bcast(theirs.data(), static_cast<int>(length), MPI_CHAR, first, m_comm);
    return "rank " + std::to_string(first) + " runs " + theirs + " but rank 0 runs " + root;
}

std::string buildFingerprint(const std::string& build)
{
    const double probe = 1.0 / 3.0;
    std::uint64_t bits = 0;
    std::memcpy(&bits, &probe, sizeof bits);
    const std::uint32_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return build + " (" + (first == 1 ? "little" : "big") + "-endian, double 1/3 = 0x" +
        [&] {
            char hex[17];
            std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(bits));
            return std::string(hex);
        }() +
        ", int " + std::to_string(sizeof(int)) + " bytes, TrialResult " +
        std::to_string(sizeof(evolution::TrialResult)) + " bytes)";
}

void broadcast(const MpiSession& session, std::string& text)
{
    long long length = static_cast<long long>(text.size());
    broadcast(session, length);
    text.resize(static_cast<std::size_t>(length));
    if (length > 0) MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, 0, session.comm());
}

void broadcast(const MpiSession& session, long long& value) { MPI_Bcast(&value, 1, MPI_LONG_LONG, 0, session.comm()); }

}  // namespace cluster
