// tests/study/reference_scores_test.cpp: reference controllers on fresh trials (study/reference_scores.h).
#include "study/reference_scores.h"

#include <gtest/gtest.h>

namespace {

TEST(ReferenceScores, ScoreReferenceDoesNotDependOnThreads)
{
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 10);
    context.task.steps = 50;
    const evolution::ReferenceController follower = evolution::referenceController("follower-avoid");
    const evolution::TrialScore one = study::scoreReference(follower, {}, context, 9, 5, 1);
    const evolution::TrialScore three = study::scoreReference(follower, {}, context, 9, 5, 3);
    EXPECT_EQ(one.mean, three.mean);
    EXPECT_EQ(one.worstOf5Mean, three.worstOf5Mean);
    EXPECT_EQ(one.trials, 9);
}

}  // namespace
