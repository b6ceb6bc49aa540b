// tests/cluster/partition_test.cpp: blocks cover each batch exactly once, evenly; modes and run hand-out.
#include "cluster/partition.h"

#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

// How often each (genome, trial) item is covered by the blocks of all ranks.
std::vector<int> coverage(int genomes, int trials, int ranks)
{
    std::vector<int> count(static_cast<std::size_t>(genomes * trials), 0);
    for (int r = 0; r < ranks; ++r) {
        const cluster::Block b = cluster::blockOf(genomes, trials, ranks, r);
        for (int g = b.genomeBegin; g < b.genomeEnd; ++g)
            for (int t = b.trialBegin; t < b.trialEnd; ++t) ++count[static_cast<std::size_t>(g * trials + t)];
    }
    return count;
}

TEST(BlockOf, EveryItemOfEveryShapeIsCoveredExactlyOnce)
{
    for (int ranks = 1; ranks <= 9; ++ranks)
        for (int genomes : {1, 2, 5, 6, 30, 31})
            for (int trials : {1, 2, 5, 500})
                for (int c : coverage(genomes, trials, ranks))
                    ASSERT_EQ(c, 1) << genomes << "x" << trials << " on " << ranks;
}

TEST(BlockOf, APopulationIsSplitByGenomesIntoBlocksDifferingByAtMostOne)
{
    // 30 genomes on 4 ranks: 8, 8, 7, 7, each on all 5 trials.
    const int expected[] = {8, 8, 7, 7};
    int begin = 0;
    for (int r = 0; r < 4; ++r) {
        const cluster::Block b = cluster::blockOf(30, 5, 4, r);
        EXPECT_EQ(b.genomeBegin, begin);
        EXPECT_EQ(b.genomes(), expected[r]);
        EXPECT_EQ(b.trialBegin, 0);
        EXPECT_EQ(b.trialEnd, 5);
        begin = b.genomeEnd;
    }
}

TEST(BlockOf, ARetestOfOneGenomeIsSplitByTrials)
{
    const cluster::Block b = cluster::blockOf(1, 500, 3, 2);
    EXPECT_EQ(b.genomeBegin, 0);
    EXPECT_EQ(b.genomeEnd, 1);
    EXPECT_EQ(b.trialBegin, 334);  // 167, 167, 166
    EXPECT_EQ(b.trialEnd, 500);
}

TEST(ChooseDistribution, AutoTakesWholeRunsWhenThereAreAtLeastAsManyAsRanks)
{
    using cluster::Distribution;
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Auto, 10, 10), Distribution::Runs);
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Auto, 10, 4), Distribution::Runs);
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Auto, 3, 4), Distribution::Genomes);
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Auto, 1, 2), Distribution::Genomes);
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Genomes, 10, 2), Distribution::Genomes);
    EXPECT_EQ(cluster::chooseDistribution(Distribution::Runs, 1, 4), Distribution::Runs);
}

TEST(RunsOfRank, RunsAreDealtRoundRobin)
{
    const std::vector<int> pending{0, 2, 3, 5, 6, 9};  // runs 1, 4, 7, 8 already finished
    EXPECT_EQ(cluster::runsOfRank(pending, 4, 0), (std::vector<int>{0, 6}));
    EXPECT_EQ(cluster::runsOfRank(pending, 4, 1), (std::vector<int>{2, 9}));
    EXPECT_EQ(cluster::runsOfRank(pending, 4, 3), (std::vector<int>{5}));
    EXPECT_TRUE(cluster::runsOfRank(pending, 8, 7).empty());
}

TEST(ParseDistribution, AnUnknownModeNamesTheFlagAndTheChoices)
{
    EXPECT_EQ(cluster::parseDistribution("genomes"), cluster::Distribution::Genomes);
    try {
        cluster::parseDistribution("ranks");
        FAIL() << "no error";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "--distribute ranks: expected auto, runs or genomes");
    }
}

}  // namespace
