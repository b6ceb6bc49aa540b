// tests/study/learning_traces_test.cpp: the learning-layer trace analysis (study/learning_traces.h).
#include "study/learning_traces.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

TEST(LearningTraces, LearningTraceAnalysisSplitsThePhasesAtTouches)
{
    // Output 0 until the wrong touch counted in row 3 is sensed (row 4 on), then ~0.9; a right touch in row 6;
    // the trace ends within the 10-step switch window, so the switch is counted from the rows there are.
    const std::string trace =
        "time,learning_out0,right_touches,wrong_touches\n"
        "0.1,0.01,0,0\n0.2,0.02,0,0\n0.3,0.03,0,1\n0.4,0.8,0,1\n0.5,0.9,0,1\n0.6,0.9,1,1\n0.7,0.95,1,1\n";
    const study::LearningTraceAnalysis a = study::analyzeLearningTraces({trace}, {"t.csv"}, "learning_out0");
    EXPECT_EQ(a.trials, 1);
    EXPECT_EQ(a.trialsWithWrongTouch, 1);
    EXPECT_EQ(a.switched, 1);
    EXPECT_EQ(a.beforeFirstTouch.steps, 3);
    EXPECT_NEAR(a.beforeFirstTouch.mean, 0.02, 1e-12);
    EXPECT_EQ(a.afterWrongTouch.steps, 3);  // rows 4-6
    EXPECT_EQ(a.afterWrongTouch.min, 0.8);
    EXPECT_EQ(a.afterRightTouch.steps, 1);
    EXPECT_EQ(a.rightTouches, 1);
    EXPECT_EQ(a.wrongTouches, 1);
    EXPECT_THROW(study::analyzeLearningTraces({trace}, {"t.csv"}, "missing_out0"), common::Error);
}

}  // namespace
