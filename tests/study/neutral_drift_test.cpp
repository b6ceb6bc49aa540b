// tests/study/neutral_drift_test.cpp: the connection layers' neutral-drift control (study/neutral_drift.h).
#include "study/neutral_drift.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "controller/connection_layer.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"

namespace {

TEST(NeutralDrift, NeutralDriftOfTheRealOperatorApproachesFive)
{
    const evolution::ExperimentConfig e =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    const std::vector<double> curve = study::neutralConnectionDrift(e, 3, 10, 1);
    ASSERT_EQ(curve.size(), 100u);
    EXPECT_EQ(curve[0], 0.0);  // empty at the start [P]
    // p_m = 0.05; a lineage is mutated in about 25 of 30 breedings, so about 83 of 99 events: 5 (1 - 0.95^83) = 4.93.
    EXPECT_GT(curve[99], 4.5);
    EXPECT_LT(curve[99], 5.3);
    EXPECT_GT(curve[10], curve[1]);
    // The closed form with one mutation event per generation is an upper bound the curve stays near (ranks 0..4
    // are not mutated): within 10 percent of it from generation 50 on.
    controller::ConnectionMutation m;
    m.probability = e.ga.mutationRate;
    m.addFactor = e.ga.connectionAddFactor;
    EXPECT_LT(curve[99], controller::neutralExpectedSize(0.0, 99, m) + 0.3);
    EXPECT_GT(curve[99], 0.9 * controller::neutralExpectedSize(0.0, 99, m));
    EXPECT_THROW(study::neutralConnectionDrift(e, 2, 1, 1), common::Error);  // stage 2 has no connection layers
}

}  // namespace
