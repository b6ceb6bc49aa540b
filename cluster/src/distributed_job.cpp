// cluster/src/distributed_job.cpp: the job-level protocol: announcement, run hand-out, results, exit status.
//
//   1. Bcast  the announcement (JSON text): {"status": S} when there is no job, else the distribution and,
//             in Runs mode, the recorded experiment and the output folder (base layers are in the states)
//   2. Runs:  rank 0 sends each rank its runs' states (checkpoint JSON); every rank runs its runs with
//             storage::runJob into DIR/run-<r>/; each sends back {"complete", "states"}
//      Genomes: every rank enters the MpiEvaluator protocol until rank 0 stops it
//   3. Bcast  the exit status
#include "cluster/distributed_job.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "storage/checkpoint_file.h"
#include "storage/experiment_file.h"
#include "storage/job.h"

namespace cluster {

namespace {

constexpr int kStatesTag = 1;
constexpr int kResultsTag = 2;

// Waits for `request` without spinning a core (a run-level rank may wait for hours).
void waitGently(MPI_Request& request, MPI_Status* status)
{
    for (;;) {
        int done = 0;
        MPI_Test(&request, &done, status);
        if (done) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

void sendText(const MpiSession& session, const std::string& text, int to, int tag)
{
    MPI_Request request;
    MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, session.comm(), &request);
    waitGently(request, MPI_STATUS_IGNORE);
}

std::string receiveText(const MpiSession& session, int from, int tag)
{
    // Probe without spinning, then receive the message of the probed size.
    MPI_Status status;
    for (;;) {
        int ready = 0;
        MPI_Iprobe(from, tag, session.comm(), &ready, &status);
        if (ready) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string text(static_cast<std::size_t>(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, from, tag, session.comm(), MPI_STATUS_IGNORE);
    return text;
}

nlohmann::json statesJson(const std::vector<evolution::RunState>& states, const evolution::ExperimentConfig& recorded)
{
    nlohmann::json list = nlohmann::json::array();
    for (const evolution::RunState& state : states) list.push_back(storage::checkpointToJson(state, recorded));
    return list;
}

std::vector<evolution::RunState> statesFromJson(const nlohmann::json& list, const evolution::ExperimentConfig& recorded,
                                                const std::string& source)
{
    std::vector<evolution::RunState> states;
    for (const nlohmann::json& state : list) states.push_back(storage::checkpointFromJson(state, recorded, source));
    return states;
}

long long broadcastStatus(const MpiSession& session, long long status)
{
    broadcast(session, status);
    return status;
}

}  // namespace

Coordinator::Coordinator(const MpiSession& session, Distribution requested, RankOptions options)
    : m_session(session), m_requested(requested), m_options(options)
{}

Coordinator::~Coordinator()
{
    if (m_phase == Phase::Start)
        cancel(2);  // an exception before plan(): let the others go
    else if (m_phase == Phase::Planned)
        fail(2);
}

void Coordinator::cancel(int status)
{
    if (m_phase != Phase::Start) return;
    std::string announcement = nlohmann::json{{"status", status}}.dump();
    broadcast(m_session, announcement);
    m_phase = Phase::Ended;
}

std::vector<int> Coordinator::plan(const evolution::ExperimentConfig& recorded, const std::string& dir,
                                   const std::vector<evolution::RunState>& states)
{
    m_recorded = &recorded;
    m_dir = dir;
    std::vector<int> pending;
    for (std::size_t i = 0; i < states.size(); ++i)
        if (!states[i].done(recorded)) pending.push_back(static_cast<int>(i));
    m_distribution = chooseDistribution(m_requested, static_cast<int>(pending.size()), m_session.size());

    nlohmann::json announcement{{"status", -1}, {"distribution", toString(m_distribution)}};
    if (m_distribution == Distribution::Runs) {
        announcement["experiment"] = storage::toJson(recorded);
        announcement["dir"] = std::filesystem::absolute(dir).string();  // another node may start elsewhere
    }
    std::string text = announcement.dump();
    broadcast(m_session, text);
    m_phase = Phase::Planned;

    if (m_distribution == Distribution::Genomes) {
        m_evaluator = std::make_unique<MpiEvaluator>(m_session, m_options.threads);
        for (std::size_t i = 0; i < states.size(); ++i) m_own.push_back(static_cast<int>(i));
        return m_own;
    }
    for (int r = 1; r < m_session.size(); ++r) {
        std::vector<evolution::RunState> theirs;
        for (int i : runsOfRank(pending, m_session.size(), r)) theirs.push_back(states[static_cast<std::size_t>(i)]);
        sendText(m_session, statesJson(theirs, recorded).dump(), r, kStatesTag);
    }
    m_own = runsOfRank(pending, m_session.size(), 0);
    return m_own;
}

bool Coordinator::run(std::vector<evolution::RunState>& states, evolution::Reporter* progress)
{
    storage::JobOptions job;
    job.threads = m_options.threads;
    job.stopAfterGenerations = m_options.stopAfterGenerations;
    job.progress = progress;
    if (m_distribution == Distribution::Genomes) {
        job.evaluator = m_evaluator.get();
        const bool complete = storage::runJob(*m_recorded, m_dir, states, job);
        m_evaluator->stop();
        m_traffic = m_evaluator->traffic();
        m_evaluator.reset();
        return complete;
    }
    std::vector<evolution::RunState> mine;
    for (int i : m_own) mine.push_back(states[static_cast<std::size_t>(i)]);
    bool complete = storage::runJob(*m_recorded, m_dir, mine, job);
    for (evolution::RunState& state : mine) states[static_cast<std::size_t>(state.run)] = std::move(state);
    for (int r = 1; r < m_session.size(); ++r) {
        const std::string source = "the states sent back by rank " + std::to_string(r);
        const nlohmann::json result = nlohmann::json::parse(receiveText(m_session, r, kResultsTag));
        complete = complete && result.at("complete").get<bool>();
        for (evolution::RunState& state : statesFromJson(result.at("states"), *m_recorded, source)) {
            if (state.run < 0 || state.run >= static_cast<int>(states.size()))
                throw common::Error(source + ": run " + std::to_string(state.run) + " is not in the job");
            states[static_cast<std::size_t>(state.run)] = std::move(state);
        }
    }
    return complete;
}

void Coordinator::finish(int status)
{
    if (m_phase == Phase::Start) {
        cancel(status);
        return;
    }
    if (m_phase != Phase::Planned) return;
    if (m_evaluator) m_evaluator->stop();
    broadcastStatus(m_session, status);
    m_phase = Phase::Ended;
}

void Coordinator::fail(int status)
{
    if (m_phase == Phase::Start) {
        cancel(status);
        return;
    }
    if (m_phase != Phase::Planned) return;
    if (m_distribution == Distribution::Runs) {
        std::fflush(stderr);
        m_session.abort(status);
    }
    finish(status);
}

std::vector<BatchTraffic> Coordinator::traffic() const { return m_evaluator ? m_evaluator->traffic() : m_traffic; }

int serveJob(const MpiSession& session, const RankOptions& options)
{
    std::string text;
    broadcast(session, text);
    const nlohmann::json announcement = nlohmann::json::parse(text);
    if (announcement.at("status").get<int>() >= 0) return announcement.at("status").get<int>();
    try {
        const Distribution distribution = parseDistribution(announcement.at("distribution").get<std::string>());
        if (distribution == Distribution::Genomes) {
            serveEvaluations(session, options.threads,
                             options.killRank == session.rank() ? options.killAfterBatches : 0);
        } else {
            const std::string source = "the job announced by rank 0";
            const evolution::ExperimentConfig recorded =
                storage::recordedExperimentFromJson(announcement.at("experiment"), source);
            const std::string dir = announcement.at("dir").get<std::string>();
            std::vector<evolution::RunState> states = statesFromJson(
                nlohmann::json::parse(receiveText(session, 0, kStatesTag)), recorded, "the states sent by rank 0");
            storage::JobOptions job;
            job.threads = options.threads;
            job.stopAfterGenerations = options.stopAfterGenerations;
            const bool complete = storage::runJob(recorded, dir, states, job);
            const nlohmann::json result{{"complete", complete}, {"states", statesJson(states, recorded)}};
            sendText(session, result.dump(), 0, kResultsTag);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "evolve: rank %d: %s\n", session.rank(), e.what());
        std::fflush(stderr);
        session.abort(2);
    }
    return static_cast<int>(broadcastStatus(session, 0));
}

}  // namespace cluster
