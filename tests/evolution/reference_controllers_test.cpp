// tests/evolution/reference_controllers_test.cpp: the hand-built reference controllers (evolution/reference_controllers.h).
#include "evolution/reference_controllers.h"

#include <array>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "sim/world.h"

namespace {

using evolution::ReferenceController;
using evolution::TrialResult;

/// Mean trial fitness of a reference over `trials` trials seeded deriveSeed({seed, t}).
double meanFitness(const ReferenceController& reference, const evolution::TaskConfig& task, int trials,
                   std::uint64_t seed = 1)
{
    evolution::TrialContext context;
    context.task = task;
    double sum = 0.0;
    for (int t = 0; t < trials; ++t)
        sum += evolution::runReferenceTrial(reference, {}, context,
                                            common::deriveSeed({seed, static_cast<std::uint64_t>(t)}))
                   .fitness;
    return sum / trials;
}

TEST(ReferenceControllers, EveryNameBuildsAValidController)
{
    for (const std::string& name : evolution::referenceControllerNames()) {
        const ReferenceController reference = evolution::referenceController(name, 5);
        EXPECT_EQ(reference.name, name);
        EXPECT_NO_THROW(controller::Controller::build(reference.layout, reference.genome)) << name;
    }
    EXPECT_EQ(evolution::referenceController("oracle").conditional, evolution::ConditionalSource::TrueTarget);
    EXPECT_EQ(evolution::referenceController("learner").conditional, evolution::ConditionalSource::Task);
}

TEST(ReferenceControllers, UnknownNameListsTheNames)
{
    try {
        evolution::referenceController("genius");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("'genius'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("follower-avoid"), std::string::npos);
    }
}

TEST(ReferenceControllers, RandomGenomeDependsOnTheSeedOnly)
{
    EXPECT_EQ(evolution::referenceController("random", 9).genome, evolution::referenceController("random", 9).genome);
    EXPECT_NE(evolution::referenceController("random", 9).genome, evolution::referenceController("random", 10).genome);
    EXPECT_EQ(evolution::referenceController("random", 9, controller::kL1Layout).layout, controller::l1Layout());
}

TEST(ReferenceControllers, FollowerScoresClearlyAboveStationaryOnPhotoFree)
{
    const evolution::TaskConfig photoFree = evolution::defaultTask(evolution::TaskKind::Phototaxis, 0);
    const double stationary = meanFitness(evolution::referenceController("stationary"), photoFree, 50);
    const double follower = meanFitness(evolution::referenceController("follower"), photoFree, 50);
    // Measured: stationary ~0.69, follower ~0.94 (mean of 50).
    EXPECT_GT(follower, stationary + 0.15);
}

TEST(ReferenceControllers, OracleIsAtLeastAsGoodAsTheLearnerOnLearn)
{
    const evolution::TaskConfig learn = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    const double learner = meanFitness(evolution::referenceController("learner"), learn, 50);
    const double oracle = meanFitness(evolution::referenceController("oracle"), learn, 50);
    const double stationary = meanFitness(evolution::referenceController("stationary"), learn, 50);
    EXPECT_EQ(stationary, 0.0);
    EXPECT_GT(learner, 1.0);  // measured ~4.4
    EXPECT_GE(oracle, learner);
}

TEST(ReferenceControllers, LastTouchRuleFollowsTouchAndFeedback)
{
    std::array<double, controller::kExternalInputCount> in{};
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 0.0), 0.0);  // no touch: held
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 1.0), 1.0);
    in[controller::kContactA] = 1.0;
    in[controller::kFeedback] = 1.0;
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 1.0), 0.0);  // right touch of A: A
    in[controller::kFeedback] = -1.0;
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 0.0), 1.0);  // wrong touch of A: B
    in[controller::kContactA] = 0.0;
    in[controller::kContactB] = 1.0;
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 1.0), 0.0);  // wrong touch of B: A
    in[controller::kFeedback] = 1.0;
    EXPECT_EQ(evolution::lastTouchConditional(in.data(), 0.0), 1.0);  // right touch of B: B
}

TEST(ReferenceControllers, IdealLearnerKnowsTheTargetFromTheFirstTouchOnAndBeatsTheLatch)
{
    // The target is fixed within a trial, so from the step that senses the first touch on, the conditional
    // input the ideal learner feeds L1 is the true target: 0 for A, 1 for B (and 0, light A, before).
    class Check : public evolution::StepObserver {
    public:
        void onStart(const sim::World& world) override { target = world.setup().target; }
        void onStep(const evolution::StepView& view) override
        {
            const double c = view.external[controller::kConditional];
            if (touched) {
                ++checked;
                mismatches += c != (target == sim::LightId::B ? 1.0 : 0.0);
            } else {
                mismatches += c != 0.0;
            }
            touched = touched || view.world->rightTouches() + view.world->wrongTouches() > 0;
        }
        sim::LightId target = sim::LightId::A;
        bool touched = false;
        int checked = 0;
        int mismatches = 0;
    };
    const evolution::TaskConfig learn = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    const ReferenceController ideal = evolution::referenceController("ideal-learner");
    EXPECT_EQ(ideal.conditional, evolution::ConditionalSource::LastTouch);
    evolution::TrialContext context;
    context.task = learn;
    int checked = 0;
    for (std::uint64_t t = 0; t < 20; ++t) {
        const std::uint64_t seed = common::deriveSeed({6, t});
        Check check;
        evolution::runReferenceTrial(ideal, {}, context, seed, {}, &check);
        EXPECT_EQ(check.mismatches, 0) << "trial " << t;
        checked += check.checked;
    }
    EXPECT_GT(checked, 1000);  // most of the 20 x 400 steps come after a touch
    EXPECT_GT(meanFitness(ideal, learn, 50), meanFitness(evolution::referenceController("learner"), learn, 50));
}

TEST(ReferenceControllers, IdealLearnerInFrontOfAnEvolvedPairNeedsAConditionalInput)
{
    const ReferenceController pair = evolution::referenceController("follower-avoid");
    const ReferenceController ideal = evolution::withIdealLearner("run 0", pair.layout, pair.genome);
    EXPECT_EQ(ideal.conditional, evolution::ConditionalSource::LastTouch);
    const ReferenceController latch = evolution::referenceController("learner");
    // L1+L2+L3: L1's conditional comes from L3, so no layer reads the external slot.
    EXPECT_THROW(evolution::withIdealLearner("run 0", latch.layout, latch.genome), common::Error);
}

TEST(ReferenceControllers, OracleIsToldTheTrueTargetOnEveryStep)
{
    class Check : public evolution::StepObserver {
    public:
        void onStart(const sim::World& world) override { target = world.setup().target; }
        void onStep(const evolution::StepView& view) override
        {
            mismatches += view.external[controller::kConditional] != (target == sim::LightId::B ? 1.0 : 0.0);
            ++steps;
        }
        sim::LightId target = sim::LightId::A;
        int steps = 0;
        int mismatches = 0;
    };
    const ReferenceController oracle = evolution::referenceController("oracle");
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);  // LEARN: the task itself gives 0
    int targetsB = 0;
    for (std::uint64_t t = 0; t < 10; ++t) {
        Check check;
        const TrialResult result =
            evolution::runReferenceTrial(oracle, {}, context, common::deriveSeed({4, t}), {}, &check);
        EXPECT_EQ(check.mismatches, 0) << "trial " << t;
        EXPECT_EQ(check.steps, context.task.steps);
        EXPECT_EQ(check.target, result.target);
        targetsB += result.target == sim::LightId::B;
    }
    EXPECT_GT(targetsB, 0);
    EXPECT_LT(targetsB, 10);
}

TEST(ReferenceControllers, OracleEqualsFollowerAvoidInPhototaxis)
{
    // In PHOTO the task's conditional input already carries the truth, so the oracle is the follower-avoid.
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 10);
    const ReferenceController oracle = evolution::referenceController("oracle");
    const ReferenceController plain = evolution::referenceController("follower-avoid");
    for (std::uint64_t t = 0; t < 5; ++t) {
        const std::uint64_t seed = common::deriveSeed({4, t});
        EXPECT_EQ(evolution::runReferenceTrial(oracle, {}, context, seed).fitness,
                  evolution::runReferenceTrial(plain, {}, context, seed).fitness)
            << "trial " << t;
    }
}

}  // namespace
