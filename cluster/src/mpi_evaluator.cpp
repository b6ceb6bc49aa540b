// cluster/src/mpi_evaluator.cpp: the batch protocol between rank 0 and the other ranks.
//
// Per batch, all collectives on the session's communicator, in this order:
//   1. Bcast   header: command (batch / stop), genomes G, trials T, settings bytes (0: as last batch)
//   2. Bcast   settings JSON (storage::batchSettingsToJson), only when they changed
//   3. Bcast   the T trial seeds
//   4. Scatter each rank's genome byte count, then Scatterv the genomes of its block (cluster::wire)
//   5. every rank scores its block (cluster::blockOf) on its own thread pool
//   6. Gather  {status, payload bytes}, then Gatherv the payloads: trial results, or an error message
// Blocks are computed by every rank from (G, T, ranks), so nothing else needs sending.
#include "cluster/mpi_evaluator.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <map>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "cluster/partition.h"
#include "cluster/wire.h"
#include "common/error.h"
#include "evolution/trial_score.h"
#include "storage/batch_settings.h"

namespace cluster {

namespace {

enum Command : long long {
    kStop = 0,
    kBatch = 1
};
constexpr int kHeaderWords = 4;

struct Header {
    long long words[kHeaderWords] = {kStop, 0, 0, 0};
    long long command() const { return words[0]; }
    int genomes() const { return static_cast<int>(words[1]); }
    int trials() const { return static_cast<int>(words[2]); }
    long long settingsBytes() const { return words[3]; }
};

constexpr std::int64_t kHeaderBytes = sizeof(Header::words);
constexpr std::int64_t kStatusBytes = 2 * sizeof(long long);

// The batch restricted to one block: the genomes of the block (copied) on the trials of the block.
struct SubBatch {
    std::vector<controller::ControllerGenome> genomes;
    evolution::EvaluationBatch batch;
};

SubBatch subBatch(const evolution::EvaluationBatch& whole, const controller::ControllerLayout& layout,
                  std::vector<controller::ControllerGenome> genomes, const Block& block)
{
    SubBatch sub;
    sub.genomes = std::move(genomes);
    sub.batch.layout = &layout;
    sub.batch.plasticity = whole.plasticity;
    sub.batch.context = whole.context;
    sub.batch.aggregation = whole.aggregation;
    sub.batch.lesioned = whole.lesioned;
    sub.batch.trialSeeds.assign(whole.trialSeeds.begin() + block.trialBegin, whole.trialSeeds.begin() + block.trialEnd);
    return sub;
}

// Scores a block; the results, genome-major, as wire bytes.
std::vector<char> scoreBlock(evolution::Evaluator& evaluator, SubBatch& sub)
{
    ByteWriter out;
    if (sub.genomes.empty() || sub.batch.trialSeeds.empty()) return out.bytes();
    sub.batch.genomes = &sub.genomes;
    std::vector<evolution::Evaluation> evaluations;
    evaluator.evaluate(sub.batch, evaluations);
    for (const evolution::Evaluation& e : evaluations)
        for (const evolution::TrialResult& t : e.trials) putTrialResult(out, t);
    return out.bytes();
}

std::string formatBytes(double bytes)
{
    char text[32];
    if (bytes >= 1e6)
        std::snprintf(text, sizeof text, "%.2f MB", bytes / 1e6);
    else if (bytes >= 1e3)
        std::snprintf(text, sizeof text, "%.1f kB", bytes / 1e3);
    else
        std::snprintf(text, sizeof text, "%.0f B", bytes);
    return text;
}

}  // namespace

MpiEvaluator::MpiEvaluator(const MpiSession& session, int threads)
    : m_session(session), m_local(evolution::makeThreadPoolEvaluator(threads))
{
    int mine = threads;
    m_totalThreads = 0;
    MPI_Reduce(&mine, &m_totalThreads, 1, MPI_INT, MPI_SUM, 0, session.comm());
}

MpiEvaluator::~MpiEvaluator() { stop(); }

void MpiEvaluator::stop()
{
    if (m_stopped) return;
    m_stopped = true;
    Header header;
    MPI_Bcast(header.words, kHeaderWords, MPI_LONG_LONG, 0, m_session.comm());
}

void MpiEvaluator::evaluate(const evolution::EvaluationBatch& batch, std::vector<evolution::Evaluation>& out)
{
    if (m_stopped) throw std::logic_error("MpiEvaluator::evaluate after stop");
    const MPI_Comm comm = m_session.comm();
    const int ranks = m_session.size();
    const int genomes = static_cast<int>(batch.genomes->size());
    const int trials = static_cast<int>(batch.trialSeeds.size());
    BatchTraffic traffic;
    traffic.genomes = genomes;
    traffic.trials = trials;

    // Everything that can fail on rank 0 before the first collective: settings and genome packing.
    std::string settings = storage::batchSettingsToJson(batch).dump();
    const bool newSettings = settings != m_lastSettings;
    std::vector<int> counts(static_cast<std::size_t>(ranks), 0), displacements(static_cast<std::size_t>(ranks), 0);
    ByteWriter packed;
    for (int r = 1; r < ranks; ++r) {
        const Block block = blockOf(genomes, trials, ranks, r);
        const std::size_t before = packed.bytes().size();
        putGenomes(packed, *batch.layout, *batch.genomes, static_cast<std::size_t>(block.genomeBegin),
                   static_cast<std::size_t>(block.genomeEnd));
        displacements[static_cast<std::size_t>(r)] = static_cast<int>(before);
        counts[static_cast<std::size_t>(r)] = static_cast<int>(packed.bytes().size() - before);
    }

    Header header;
    header.words[0] = kBatch;
    header.words[1] = genomes;
    header.words[2] = trials;
    header.words[3] = newSettings ? static_cast<long long>(settings.size()) : 0;
    MPI_Bcast(header.words, kHeaderWords, MPI_LONG_LONG, 0, comm);
    if (newSettings) {
        MPI_Bcast(settings.data(), static_cast<int>(settings.size()), MPI_CHAR, 0, comm);
        m_lastSettings = std::move(settings);
    }
    std::vector<std::uint64_t> seeds = batch.trialSeeds;
    MPI_Bcast(seeds.data(), trials, MPI_UINT64_T, 0, comm);
    int ownCount = 0;
    MPI_Scatter(counts.data(), 1, MPI_INT, &ownCount, 1, MPI_INT, 0, comm);
    MPI_Scatterv(packed.bytes().data(), counts.data(), displacements.data(), MPI_CHAR, nullptr, 0, MPI_CHAR, 0, comm);
    const std::int64_t receivers = ranks - 1;
    traffic.bytesOut = receivers *
            (kHeaderBytes + static_cast<std::int64_t>(trials * sizeof(std::uint64_t)) +
             static_cast<std::int64_t>(sizeof(int))) +
        static_cast<std::int64_t>(packed.bytes().size());
    traffic.settingsBytes = receivers * header.settingsBytes();

    // Rank 0's own block; an error is kept until the others have answered.
    const Block own = blockOf(genomes, trials, ranks, 0);
    std::exception_ptr ownError;
    std::vector<char> ownResults;
    try {
        SubBatch sub = subBatch(batch, *batch.layout,
                                std::vector<controller::ControllerGenome>(batch.genomes->begin() + own.genomeBegin,
                                                                          batch.genomes->begin() + own.genomeEnd),
                                own);
        ownResults = scoreBlock(*m_local, sub);
    } catch (...) {
        ownError = std::current_exception();
    }

    long long status[2] = {0, 0};
    std::vector<long long> statuses(2 * static_cast<std::size_t>(ranks), 0);
    MPI_Gather(status, 2, MPI_LONG_LONG, statuses.data(), 2, MPI_LONG_LONG, 0, comm);
    std::vector<int> backCounts(static_cast<std::size_t>(ranks), 0),
        backDisplacements(static_cast<std::size_t>(ranks), 0);
    int total = 0;
    for (int r = 1; r < ranks; ++r) {
        backDisplacements[static_cast<std::size_t>(r)] = total;
        backCounts[static_cast<std::size_t>(r)] = static_cast<int>(statuses[2 * static_cast<std::size_t>(r) + 1]);
        total += backCounts[static_cast<std::size_t>(r)];
    }
    std::vector<char> back(static_cast<std::size_t>(total));
    MPI_Gatherv(nullptr, 0, MPI_CHAR, back.data(), backCounts.data(), backDisplacements.data(), MPI_CHAR, 0, comm);
    traffic.bytesBack = receivers * kStatusBytes + total;
    m_traffic.push_back(traffic);

    if (ownError) std::rethrow_exception(ownError);
    for (int r = 1; r < ranks; ++r) {
        if (statuses[2 * static_cast<std::size_t>(r)] != 0) {
            const char* message = back.data() + backDisplacements[static_cast<std::size_t>(r)];
            throw common::Error(
                "rank " + std::to_string(r) + ": " +
                std::string(message, static_cast<std::size_t>(backCounts[static_cast<std::size_t>(r)])));
        }
    }

    out.assign(static_cast<std::size_t>(genomes), evolution::Evaluation{});
    for (evolution::Evaluation& e : out) e.trials.resize(static_cast<std::size_t>(trials));
    for (int r = 0; r < ranks; ++r) {
        const Block block = blockOf(genomes, trials, ranks, r);
        const char* data = r == 0 ? ownResults.data() : back.data() + backDisplacements[static_cast<std::size_t>(r)];
        const std::size_t size =
            r == 0 ? ownResults.size() : static_cast<std::size_t>(backCounts[static_cast<std::size_t>(r)]);
        if (size != static_cast<std::size_t>(block.items()) * kTrialResultBytes)
            throw common::Error("rank " + std::to_string(r) + ": sent " + std::to_string(size) +
                                " bytes of results, expected " +
                                std::to_string(static_cast<std::size_t>(block.items()) * kTrialResultBytes));
        ByteReader in(data, size, "results of rank " + std::to_string(r));
        for (int g = block.genomeBegin; g < block.genomeEnd; ++g)
            for (int t = block.trialBegin; t < block.trialEnd; ++t)
                out[static_cast<std::size_t>(g)].trials[static_cast<std::size_t>(t)] = getTrialResult(in);
    }
    // As the serial evaluator does: one aggregate over the genome's trials in order.
    for (evolution::Evaluation& e : out) e.fitness = evolution::aggregate(e.trials, batch.aggregation);
}

void serveEvaluations(const MpiSession& session, int threads, int killAfterBatches)
{
    const MPI_Comm comm = session.comm();
    const int ranks = session.size();
    const int rank = session.rank();
    int mine = threads;
    MPI_Reduce(&mine, nullptr, 1, MPI_INT, MPI_SUM, 0, comm);
    const std::unique_ptr<evolution::Evaluator> evaluator = evolution::makeThreadPoolEvaluator(threads);
    storage::BatchSettings settings;
    std::string settingsError = "no settings received";
    for (int batches = 1;; ++batches) {
        Header header;
        MPI_Bcast(header.words, kHeaderWords, MPI_LONG_LONG, 0, comm);
        if (header.command() == kStop) return;
        if (header.settingsBytes() > 0) {
            std::string text(static_cast<std::size_t>(header.settingsBytes()), '\0');
            MPI_Bcast(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, comm);
            try {
                settings = storage::batchSettingsFromJson(nlohmann::json::parse(text), "batch settings from rank 0");
                settingsError.clear();
            } catch (const std::exception& e) {
                settingsError = e.what();
            }
        }
        std::vector<std::uint64_t> seeds(static_cast<std::size_t>(header.trials()));
        MPI_Bcast(seeds.data(), header.trials(), MPI_UINT64_T, 0, comm);
        int count = 0;
        MPI_Scatter(nullptr, 1, MPI_INT, &count, 1, MPI_INT, 0, comm);
        std::vector<char> bytes(static_cast<std::size_t>(count));
        MPI_Scatterv(nullptr, nullptr, nullptr, MPI_CHAR, bytes.data(), count, MPI_CHAR, 0, comm);
        if (killAfterBatches > 0 && batches >= killAfterBatches) std::raise(SIGKILL);

        long long status[2] = {0, 0};
        std::vector<char> payload;
        try {
            if (!settingsError.empty()) throw common::Error(settingsError);
            const Block block = blockOf(header.genomes(), header.trials(), ranks, rank);
            ByteReader in(bytes.data(), bytes.size(), "genomes from rank 0");
            evolution::EvaluationBatch whole;
            whole.plasticity = settings.plasticity;
            whole.context = settings.context;
            whole.aggregation = settings.aggregation;
            whole.lesioned = settings.lesioned;
            whole.trialSeeds = std::move(seeds);
            SubBatch sub = subBatch(whole, settings.layout,
                                    getGenomes(in, settings.layout, static_cast<std::size_t>(block.genomes())), block);
            if (!in.atEnd())
                throw common::Error("genomes from rank 0: " + std::to_string(in.remaining()) + " bytes left over");
            payload = scoreBlock(*evaluator, sub);
        } catch (const std::exception& e) {
            status[0] = 1;
            const std::string message = e.what();
            payload.assign(message.begin(), message.end());
        }
        status[1] = static_cast<long long>(payload.size());
        MPI_Gather(status, 2, MPI_LONG_LONG, nullptr, 2, MPI_LONG_LONG, 0, comm);
        MPI_Gatherv(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, nullptr, nullptr, nullptr, MPI_CHAR, 0,
                    comm);
    }
}

std::string trafficSummary(const std::vector<BatchTraffic>& traffic)
{
    struct Sum {
        int batches = 0;
        double out = 0.0;
        double back = 0.0;
        int settingsSent = 0;
        double settingsBytes = 0.0;
    };
    std::map<std::pair<int, int>, Sum> shapes;  // (genomes, trials)
    for (const BatchTraffic& t : traffic) {
        Sum& s = shapes[{-t.genomes, t.trials}];  // most genomes first: generations before retests
        ++s.batches;
        s.out += static_cast<double>(t.bytesOut);
        s.back += static_cast<double>(t.bytesBack);
        s.settingsSent += t.settingsBytes > 0 ? 1 : 0;
        s.settingsBytes += static_cast<double>(t.settingsBytes);
    }
    std::string text;
    for (const auto& [shape, s] : shapes) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "%d genomes x %d trials (%d batches): %s out, %s back per batch; settings %d times, %s in all\n",
                      -shape.first, shape.second, s.batches, formatBytes(s.out / s.batches).c_str(),
                      formatBytes(s.back / s.batches).c_str(), s.settingsSent, formatBytes(s.settingsBytes).c_str());
        text += line;
    }
    return text;
}

}  // namespace cluster
