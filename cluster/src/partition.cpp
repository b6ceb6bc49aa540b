// cluster/src/partition.cpp: distribution mode, batch blocks and run assignment (see partition.h).
#include "cluster/partition.h"

#include "common/error.h"

namespace cluster {

namespace {

// [begin, end) of part `part` of `count` items cut into `parts` contiguous pieces differing by at most one.
void slice(int count, int parts, int part, int& begin, int& end)
{
    const int base = count / parts;
    const int extra = count % parts;  // the first `extra` parts get one more
    begin = part * base + (part < extra ? part : extra);
    end = begin + base + (part < extra ? 1 : 0);
}

}  // namespace

Distribution parseDistribution(const std::string& text)
{
    if (text == "auto") return Distribution::Auto;
    if (text == "runs") return Distribution::Runs;
    if (text == "genomes") return Distribution::Genomes;
    throw common::Error("--distribute " + text + ": expected auto, runs or genomes");
}

const char* toString(Distribution distribution)
{
    switch (distribution) {
    case Distribution::Auto: return "auto";
    case Distribution::Runs: return "runs";
    case Distribution::Genomes: return "genomes";
    }
    return "?";
}

Distribution chooseDistribution(Distribution requested, int pendingRuns, int ranks)
{
    if (requested != Distribution::Auto) return requested;
    return pendingRuns >= ranks ? Distribution::Runs : Distribution::Genomes;
}

Block blockOf(int genomes, int trials, int ranks, int rank)
{
    Block block;
    if (genomes >= ranks) {
        slice(genomes, ranks, rank, block.genomeBegin, block.genomeEnd);
        block.trialEnd = trials;
    } else {
        block.genomeEnd = genomes;
        slice(trials, ranks, rank, block.trialBegin, block.trialEnd);
    }
    return block;
}

std::vector<int> runsOfRank(const std::vector<int>& pendingRuns, int ranks, int rank)
{
    std::vector<int> mine;
    for (std::size_t i = static_cast<std::size_t>(rank); i < pendingRuns.size(); i += static_cast<std::size_t>(ranks))
        mine.push_back(pendingRuns[i]);
    return mine;
}

}  // namespace cluster
