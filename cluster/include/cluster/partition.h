// cluster/partition.h: who does what in an MPI job: the distribution mode, each rank's block of a batch and
// its runs. Pure functions of (sizes, ranks, rank), so every rank computes the same answer without asking.
#pragma once

#include <string>
#include <vector>

namespace cluster {

/// How a job is spread over ranks (evolve --distribute).
enum class Distribution {
    Auto,     ///< Runs if there are at least as many unfinished runs as ranks, else Genomes
    Runs,     ///< whole runs per rank (round-robin), each rank evaluating on its own threads
    Genomes,  ///< runs one after another; each generation's (genome, trial) work split over all ranks
};

/// "auto" / "runs" / "genomes"; anything else throws common::Error naming --distribute.
Distribution parseDistribution(const std::string& text);
const char* toString(Distribution distribution);
/// Resolves Auto: Runs when pendingRuns >= ranks (every rank gets a whole run and no generation waits on
/// the network), Genomes otherwise. Runs and Genomes are returned as given.
Distribution chooseDistribution(Distribution requested, int pendingRuns, int ranks);

/// A rank's share of a batch: genomes [genomeBegin, genomeEnd) on trials [trialBegin, trialEnd).
struct Block {
    int genomeBegin = 0;
    int genomeEnd = 0;
    int trialBegin = 0;
    int trialEnd = 0;

    int genomes() const { return genomeEnd - genomeBegin; }
    int trials() const { return trialEnd - trialBegin; }
    int items() const { return genomes() * trials(); }  ///< (genome, trial) pairs
};

/// With genomes >= ranks, contiguous genome blocks whose sizes differ by at most one, each on every trial;
/// otherwise (a retest: one genome on many trials) every genome on a contiguous block of trials. Blocks of
/// all ranks cover the batch exactly once; some may be empty.
Block blockOf(int genomes, int trials, int ranks, int rank);

/// Rank `rank`'s share of `pendingRuns` (run indices, in order): every ranks-th one, starting at `rank`.
std::vector<int> runsOfRank(const std::vector<int>& pendingRuns, int ranks, int rank);

}  // namespace cluster
