// tests/study/task_check_evolved_test.cpp: `analyze task --from-job` (study/task_check_evolved.h): pairwise selection
// and medians on hand-computed values, the v3 criteria's pass/fail, and the check on a tiny finished layered job,
// its figures against the run's layers evaluated directly through evolution::runReferenceTrial.
#include "study/task_check_evolved.h"

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/rng.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"
#include "storage/job.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"
#include "storage/summary_file.h"
#include "study/study_folder.h"
#include "support/finished_job.h"

namespace study {
namespace {

namespace fs = std::filesystem;
using evolution::TrialResult;

std::vector<TrialResult> trials(const std::vector<double>& fitness)
{
    std::vector<TrialResult> out;
    for (double f : fitness) {
        TrialResult r;
        r.fitness = f;
        out.push_back(r);
    }
    return out;
}

TEST(EvolvedTaskCheck, PairwiseSelectionComparesEachGroupOfFiveUnderTheRule)
{
    // Group 1: worst 0.1 vs 0.2 (loss), means 0.5 vs 0.2 (win); group 2: equal (tie); the last 2 trials: no group.
    const auto with = trials({0.1, 0.9, 0.9, 0.5, 0.1, 0.3, 0.3, 0.3, 0.3, 0.3, 9.0, 9.0});
    const auto without = trials({0.2, 0.2, 0.2, 0.2, 0.2, 0.3, 0.3, 0.3, 0.3, 0.3, 0.0, 0.0});
    const PairwiseSelection min = pairwiseSelection("x", with, without, evolution::Aggregation::Min);
    EXPECT_EQ(min.groups, 2);
    EXPECT_EQ(min.wins, 0);
    EXPECT_EQ(min.ties, 1);
    EXPECT_EQ(min.losses, 1);
    const PairwiseSelection mean = pairwiseSelection("x", with, without, evolution::Aggregation::Mean);
    EXPECT_EQ(mean.wins, 1);
    EXPECT_EQ(mean.ties, 1);
    EXPECT_EQ(mean.losses, 0);
    EXPECT_EQ(mean.layer, "x");
}

TEST(EvolvedTaskCheck, MedianLeavesOutNonFiniteValues)
{
    EXPECT_EQ(medianOf({3.0, 1.0, 2.0}), 2.0);
    EXPECT_EQ(medianOf({4.0, 1.0, 2.0, 3.0}), 2.5);
    EXPECT_EQ(medianOf({1.0, std::nan(""), 5.0}), 3.0);
    EXPECT_TRUE(std::isnan(medianOf({})));
}

EvolvedStageCheck avoidanceStage(const std::vector<double>& roomMeans, double roomWorst)
{
    EvolvedStageCheck s;
    s.role = LayerRole::Avoidance;
    for (double m : roomMeans) {
        EvolvedAvoidanceRun r;
        r.room.mean = m;
        r.room.worstOf5 = roomWorst;
        s.avoidance.push_back(r);
    }
    return s;
}

EvolvedStageCheck learningStage(double latchWorst, double idealWorst)
{
    EvolvedStageCheck s;
    s.role = LayerRole::Learning;
    EvolvedLearningRun r;
    r.latchHandL2.worstOf5 = latchWorst;
    r.idealHandL2.worstOf5 = idealWorst;
    s.learning = {r, r, r};
    return s;
}

TEST(EvolvedTaskCheck, CriteriaAreTheMediansAgainstSpecBounds)
{
    // Median of {0.02, 0.05, 0.06} = 0.05 >= 0.04, but worst-of-5 0.09 < 0.10; the latch 2.6 >= 2.5, ideal above.
    std::vector<Criterion> c =
        evaluateEvolvedCriteria({avoidanceStage({0.02, 0.06, 0.05}, 0.09), learningStage(2.6, 3.0)});
    ASSERT_EQ(c.size(), 4u);
    EXPECT_EQ(c[0].id, "v3a1");
    EXPECT_DOUBLE_EQ(c[0].measured, 0.05);
    EXPECT_TRUE(c[0].pass);
    EXPECT_FALSE(c[1].pass);
    EXPECT_TRUE(c[2].pass);
    EXPECT_TRUE(c[3].pass);
    EXPECT_FALSE(criteriaPass(c));
    c = evaluateEvolvedCriteria({learningStage(2.4, 2.4)});
    EXPECT_FALSE(c[0].applicable);
    EXPECT_FALSE(c[2].pass);
    EXPECT_FALSE(c[3].pass);  // not above the latch
}

fs::path tinyJob(const std::string& name)
{
    return testing_support::finishedTinyLayeredJob("le-task-evolved-test", name, "tiny-evolved", 5);
}

EvolvedCheckOptions tinyOptions()
{
    EvolvedCheckOptions o;
    o.trials = 10;
    o.randomGenomes = 2;
    o.randomGenomeTrials = 5;
    o.threads = 2;
    return o;
}

std::vector<TrialResult> direct(const evolution::ReferenceController& r, const controller::PlasticityConfig& plasticity,
                                const evolution::TrialContext& context, int n, std::uint64_t seed)
{
    std::vector<TrialResult> out;
    for (int t = 0; t < n; ++t)
        out.push_back(evolution::runReferenceTrial(
            r, plasticity, context, common::deriveSeed({taskCheckTrialBase(seed), static_cast<std::uint64_t>(t)})));
    return out;
}

std::string errorOf(const std::string& dir, const EvolvedCheckOptions& options)
{
    try {
        (void)runEvolvedTaskCheck(dir, options);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(EvolvedTaskCheck, MeasuresEachRunOverItsOwnEvolvedLayers)
{
    const fs::path dir = tinyJob("check");
    const EvolvedTaskCheck check = runEvolvedTaskCheck(dir.string(), tinyOptions());
    EXPECT_EQ(check.runs, 2);
    ASSERT_EQ(check.stages.size(), 2u);
    EXPECT_EQ(check.stages[0].index, 1);
    EXPECT_EQ(check.stages[1].index, 2);
    const StudyFolder folder = loadStudyFolder(dir.string());
    const std::vector<evolution::StagePlan> plans = evolution::planStages(folder.experiment);

    // Avoidance, run 1: the evolved L1 alone in stage 0's layout, on the check's trials of stage 1.
    const storage::ControllerFile l1l2 =
        storage::loadController(storage::stageBestPath(storage::runFolderPath(dir.string(), 1), 1));
    evolution::ReferenceController alone;
    alone.layoutName = "custom";
    alone.layout = plans[0].layout;
    alone.genome.layers = {l1l2.genome.layers[0]};
    const auto aloneTrials = direct(alone, l1l2.plasticity, plans[1].context, 10, 2026);
    const EvolvedAvoidanceRun& a = check.stages[0].avoidance[1];
    EXPECT_EQ(a.alone.mean, evolution::aggregate(aloneTrials, evolution::Aggregation::Mean));
    evolution::ReferenceController skirt = alone;
    skirt.layout = l1l2.layout;
    skirt.genome.layers.push_back(evolution::skirtingLayer());
    const auto skirtTrials = direct(skirt, l1l2.plasticity, plans[1].context, 10, 2026);
    ASSERT_EQ(a.handBuilt.size(), 2u);
    EXPECT_EQ(a.handBuilt[1].mean, evolution::aggregate(skirtTrials, evolution::Aggregation::Mean));
    EXPECT_DOUBLE_EQ(a.room.mean, std::max(a.handBuilt[0].mean, a.handBuilt[1].mean) - a.alone.mean);
    EXPECT_EQ(a.roomSelected, a.room.worstOf5);  // the tiny job selects by the worst trial
    EXPECT_EQ(a.pairwise.groups, 2);
    EXPECT_EQ(a.pairwise.wins + a.pairwise.ties + a.pairwise.losses, 2);

    // Learning, run 0: the latch in front of the run's evolved L1+L2.
    const storage::ControllerFile full =
        storage::loadController(storage::stageBestPath(storage::runFolderPath(dir.string(), 0), 2));
    evolution::ReferenceController latch;
    latch.layoutName = "custom";
    latch.layout = full.layout;
    latch.genome.layers = {full.genome.layers[0], full.genome.layers[1], evolution::latchLayer()};
    const EvolvedLearningRun& l = check.stages[1].learning[0];
    EXPECT_EQ(
        l.latch.mean,
        evolution::aggregate(direct(latch, full.plasticity, plans[2].context, 10, 2026), evolution::Aggregation::Mean));
    EXPECT_EQ(l.relativeBar, 0.5 * l.latch.mean);
    EXPECT_EQ(l.relativeLearner, l.evolved.mean >= l.relativeBar);
    EXPECT_EQ(l.absoluteLearner, l.evolved.mean >= check.stages[1].absoluteBar);
    EXPECT_DOUBLE_EQ(check.stages[1].absoluteBar,
                     check.stages[1].chance + 0.5 * (check.stages[1].ceiling - check.stages[1].chance));
    EXPECT_TRUE(std::isfinite(l.jobRetest));
    EXPECT_EQ(check.criteria.size(), 4u);

    const nlohmann::json j = toJson(check);
    EXPECT_EQ(j["format"], "layered-evolution-task-check-evolved");
    EXPECT_EQ(j["stages"][1]["learnerCriterion"]["relativeLearners"].is_number(), true);
    const std::string markdown = formatEvolvedTaskCheck(check);
    EXPECT_NE(markdown.find("Learner criterion, absolute"), std::string::npos);
    EXPECT_NE(markdown.find("Relative"), std::string::npos);

    // The same at another thread count, bit for bit.
    EvolvedCheckOptions one = tinyOptions();
    one.threads = 1;
    one.stages = {1};
    EXPECT_EQ(runEvolvedTaskCheck(dir.string(), one).stages[0].avoidance[1].room.mean, a.room.mean);
}

TEST(EvolvedTaskCheck, RejectsAnUnfinishedFolderAndStagesOutOfRangeOrOfNoLayerKind)
{
    const fs::path empty = fs::temp_directory_path() / ("le-task-evolved-test-" + std::to_string(getpid())) / "empty";
    fs::create_directories(empty);
    EXPECT_EQ(errorOf(empty.string(), tinyOptions()).rfind("--from-job " + empty.string() + ": not a finished job", 0),
              0u);
    const fs::path dir = tinyJob("errors");
    EvolvedCheckOptions o = tinyOptions();
    o.stages = {3};
    EXPECT_EQ(errorOf(dir.string(), o), "--stage 3: expected 0..2 (the job has 3 stages)");
    o.stages = {0};
    EXPECT_EQ(errorOf(dir.string(), o).rfind("--stage 0: stage 0 'phototaxis' evolves no avoidance or learning", 0),
              0u);
    o.stages = {};
    o.trials = 4;
    EXPECT_EQ(errorOf(dir.string(), o), "--trials 4: expected 5..1000000");
}

}  // namespace
}  // namespace study
