// tests/evolution/experiment_test.cpp: the controllers a stage may name (their layouts: stage_plan_test.cpp).
#include "evolution/experiment.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "support/tiny_layered.h"

namespace evolution {
namespace {

TEST(StageControllers, TheListIsTheEmbeddedLayoutsThePaperLayoutsFirst)
{
    const std::vector<std::string> all = controller::embeddedLayoutNames();
    const std::vector<std::string> names(all.begin(), all.begin() + 5);
    EXPECT_EQ(names, (std::vector<std::string>{"mono", "mono-conditional", "L1", "L1+L2", "L1+L2+L3"}));
    EXPECT_TRUE(isStageController("L1+L3"));
    for (const std::string& name : controller::paperLayoutNames()) EXPECT_TRUE(isStageController(name)) << name;
    EXPECT_TRUE(isStageController(kMonoConditionalController));
    EXPECT_FALSE(isStageController("L2"));
    EXPECT_FALSE(isStageController(""));
}

}  // namespace
}  // namespace evolution
