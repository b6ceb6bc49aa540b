// tests/apps/evolve_cli_test.cpp: evolve and plot as a user runs them: the output-folder contract, resume,
// determinism across thread counts, and one test per bad-input case (exit 2, one line, no files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::lines;
using testing_support::slurp;
using testing_support::withoutSeconds;
using Result = testing_support::ProcessResult;

// A fresh folder per test, under the build tree.
fs::path scratch(const std::string& name) { return testing_support::freshFolder(TEST_SCRATCH, name); }

Result run(const fs::path& cwd, const std::string& command) { return testing_support::runShell(cwd, command); }

const std::string kEvolve = EVOLVE_BIN;
const std::string kPlot = PLOT_BIN;
// A tiny layered job: 3 stages x 2 generations, 6 genomes, 2 short trials, small re-tests.
const std::string kTiny =
    " --experiment layered --generations 2 --population 6 --trials 2 --set stages.0.task.steps=40"
    " --set stages.1.task.steps=40 --set stages.2.task.steps=40 --set stages.0.retests.0.trials=5"
    " --set stages.1.retests.0.trials=5 --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5 --no-plot";

nlohmann::json readJson(const fs::path& path)
{
    return nlohmann::json::parse(slurp(path));  // throws (and fails the test) if malformed
}

int count(const std::string& text, char c) { return static_cast<int>(std::count(text.begin(), text.end(), c)); }

TEST(EvolveCli, ListShowsEveryPresetWithItsSection)
{
    const Result r = run(scratch("list"), kEvolve + " --list");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* name : {"incremental", "layered", "merging", "merging-connections", "modularised", "modularised-learning",
                             "monolithic", "monolithic-biased", "monolithic-phototaxis", "monolithic-phototaxis-obstacles"})
        EXPECT_NE(r.out.find(std::string(name) + " "), std::string::npos) << name;
    EXPECT_NE(r.out.find("3.2.4"), std::string::npos);
    EXPECT_EQ(lines(r.out).size(), 10u);
}

TEST(EvolveCli, DryRunPrintsTheResolvedConfigurationAndWritesNothing)
{
    const fs::path dir = scratch("dry-run");
    const Result r = run(dir, kEvolve + " --experiment layered --generations 7 --runs 3 --set ga.mutationRate=0.02"
                                        " --set stages.1.task.steps=33 --dry-run");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json config = nlohmann::json::parse(r.out);
    EXPECT_EQ(config["runs"], 3);
    EXPECT_DOUBLE_EQ(config["ga"]["mutationRate"].get<double>(), 0.02);
    ASSERT_EQ(config["stages"].size(), 3u);
    for (const nlohmann::json& stage : config["stages"]) EXPECT_EQ(stage["generations"], 7);
    EXPECT_EQ(config["stages"][1]["task"]["steps"], 33);
    EXPECT_FALSE(fs::exists(dir / "results"));
}

TEST(EvolveCli, WorldFlagIsAboveThePresetAndBelowSet)
{
    const fs::path dir = scratch("world-flag");
    std::ofstream(dir / "w.json") << R"({"arenaWidth": 110, "haltSteps": 50})";
    Result r = run(dir, kEvolve + " --experiment layered --dry-run");
    ASSERT_EQ(r.status, 0) << r.err;
    nlohmann::json config = nlohmann::json::parse(r.out);
    EXPECT_EQ(config["worldProfile"], "calibrated");  // the presets' default world (docs/WORLDS.md)
    EXPECT_EQ(config["world"]["arenaWidth"], 110.0);
    r = run(dir, kEvolve + " --experiment layered --world w.json --set world.haltSteps=30 --dry-run");
    ASSERT_EQ(r.status, 0) << r.err;
    config = nlohmann::json::parse(r.out);
    EXPECT_EQ(config["worldProfile"], "file:w.json");
    EXPECT_EQ(config["world"]["arenaWidth"], 110.0);
    EXPECT_EQ(config["world"]["haltSteps"], 30);
}

TEST(EvolveCli, TinyJobWritesTheWholeOutputFolderContract)
{
    const fs::path dir = scratch("contract");
    const Result r = run(dir, kEvolve + kTiny + " --runs 2 --threads 2 --out job");
    ASSERT_EQ(r.status, 0) << r.err;
    const fs::path job = dir / "job";
    const nlohmann::json manifest = readJson(job / "manifest.json");
    EXPECT_EQ(manifest["experiment"]["name"], "layered");
    EXPECT_EQ(manifest["experiment"]["ga"]["population"], 6);
    EXPECT_EQ(manifest["runSeeds"].size(), 2u);
    EXPECT_FALSE(manifest["programVersion"].get<std::string>().empty());
    // The commit of the build, as --version prints it ("evolve 0.1.0 (commit C)").
    const Result version = run(dir, kEvolve + " --version");
    ASSERT_EQ(version.status, 0) << version.err;
    EXPECT_EQ(version.out, "evolve " + manifest["programVersion"].get<std::string>() + " (commit " +
                               manifest["gitCommit"].get<std::string>() + ")\n");
    EXPECT_TRUE(manifest["startTime"].is_string());
    EXPECT_TRUE(manifest["endTime"].is_string());
    EXPECT_EQ(manifest["threads"], 2);
    EXPECT_EQ(manifest["commandLine"][0], kEvolve);
    for (const char* run : {"run-000", "run-001"}) {
        const fs::path runDir = job / run;
        const std::string csv = slurp(runDir / "generations.csv");
        const std::vector<std::string> rows = lines(csv);
        ASSERT_EQ(rows.size(), 1u + 3 * 2) << run;  // header + 3 stages x 2 generations
        EXPECT_EQ(rows[0].rfind("run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,", 0), 0u);
        for (const std::string& row : rows) EXPECT_EQ(count(row, ','), count(rows[0], ',')) << row;
        for (int k = 0; k < 3; ++k) {
            const nlohmann::json best = readJson(runDir / ("stage-" + std::to_string(k) + "-best.json"));
            EXPECT_EQ(best["stage"], k);
            EXPECT_EQ(best["trialSeeds"].size(), 2u);
        }
        const nlohmann::json best = readJson(runDir / "best.json");
        EXPECT_EQ(best, readJson(runDir / "stage-2-best.json"));
        readJson(runDir / "checkpoint.json");
        for (const char* layer : {"layer-phototaxis.json", "layer-avoidance.json", "layer-learning.json"})
            EXPECT_EQ(readJson(runDir / layer)["format"], "layered-evolution-layer") << layer;
    }
    const nlohmann::json summary = readJson(job / "summary.json");
    ASSERT_EQ(summary["stages"].size(), 3u);
    EXPECT_EQ(summary["stages"][0]["metrics"]["best_fitness"]["runs"].size(), 2u);
    EXPECT_TRUE(summary["stages"][1]["metrics"].contains("retest.photo-obstacles-without-avoidance.mean"));
    const std::vector<std::string> summaryRows = lines(slurp(job / "summary.csv"));
    EXPECT_EQ(summaryRows[0], "stage,stage_name,metric,n,mean,median,min,max,q1,q3,iqr,run_000,run_001");
    EXPECT_GT(summaryRows.size(), 10u);
    EXPECT_NE(r.out.find("results: job"), std::string::npos);
    EXPECT_FALSE(fs::exists(job / "figures"));  // --no-plot
    // No temporary file is left behind.
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(job))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(EvolveCli, WithoutOutAJobGetsANewFolderUnderResults)
{
    const fs::path dir = scratch("default-out");
    const Result r = run(dir, kEvolve + " --experiment layered --runs 1 --population 6 --trials 1 --no-plot --set "
                                        "'stages=[{\"name\": \"p\", \"controller\": \"L1\", \"generations\": 1, "
                                        "\"task\": {\"kind\": \"phototaxis\", \"steps\": 20, \"obstacles\": 0}}]'");
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(fs::is_directory(dir / "results"));
    const fs::directory_entry job = *fs::directory_iterator(dir / "results");
    EXPECT_EQ(job.path().filename().string().rfind("layered-20", 0), 0u) << job.path();
    EXPECT_NE(r.err.find("writing to results/layered-"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(job.path() / "run-000" / "best.json"));
}

TEST(EvolveCli, ResumeAfterAnInterruptionFinishesLikeAnUninterruptedJob)
{
    const fs::path dir = scratch("resume");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 2 --threads 1 --out whole").status, 0);
    const Result stopped = run(dir, kEvolve + kTiny + " --runs 2 --threads 1 --out cut --stop-after-generations 8");
    ASSERT_EQ(stopped.status, 3) << stopped.err;
    EXPECT_NE(stopped.err.find("--resume cut"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "cut" / "summary.json"));
    EXPECT_EQ(lines(slurp(dir / "cut" / "run-001" / "generations.csv")).size(), 1u + 2);  // 6 of run 0, 2 of run 1
    const Result resumed = run(dir, kEvolve + " --resume cut --threads 2 --quiet --no-plot");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    for (const char* runDir : {"run-000", "run-001"}) {
        EXPECT_EQ(withoutSeconds(dir / "whole" / runDir / "generations.csv"), withoutSeconds(dir / "cut" / runDir / "generations.csv"));
        EXPECT_EQ(slurp(dir / "whole" / runDir / "best.json"), slurp(dir / "cut" / runDir / "best.json"));
        EXPECT_EQ(slurp(dir / "whole" / runDir / "layer-learning.json"), slurp(dir / "cut" / runDir / "layer-learning.json"));
    }
    EXPECT_EQ(slurp(dir / "whole" / "summary.json"), slurp(dir / "cut" / "summary.json"));
    EXPECT_EQ(readJson(dir / "cut" / "manifest.json")["resumes"].size(), 1u);
}

TEST(EvolveCli, RunsSideBySideGiveTheSameResultsAsOneAfterAnother)
{
    const fs::path dir = scratch("threads");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 1 --out serial --quiet").status, 0);
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 2 --out side-by-side --quiet").status, 0);  // 3 runs >= 2 threads
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 4 --out pool --quiet").status, 0);  // 3 runs < 4: thread pool
    for (const char* other : {"side-by-side", "pool"}) {
        for (const char* runDir : {"run-000", "run-001", "run-002"}) {
            EXPECT_EQ(withoutSeconds(dir / "serial" / runDir / "generations.csv"),
                      withoutSeconds(dir / other / runDir / "generations.csv")) << other << " " << runDir;
            EXPECT_EQ(slurp(dir / "serial" / runDir / "best.json"), slurp(dir / other / runDir / "best.json")) << other;
        }
        EXPECT_EQ(slurp(dir / "serial" / "summary.csv"), slurp(dir / other / "summary.csv")) << other;
    }
}

TEST(EvolveCli, BaseLayersReplaceAndFreezeTheFirstStagesLayer)
{
    const fs::path dir = scratch("base-layers");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out donor --quiet").status, 0);
    const fs::path layer = dir / "donor" / "run-000" / "layer-phototaxis.json";
    const Result r = run(dir, kEvolve + kTiny + " --runs 1 --out child --quiet --seed 99 --base-layers " + layer.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json donor = readJson(layer);
    const nlohmann::json best = readJson(dir / "child" / "run-000" / "stage-0-best.json");
    EXPECT_EQ(best["frozen"], nlohmann::json::array({"phototaxis"}));
    EXPECT_EQ(readJson(dir / "child" / "manifest.json")["experiment"]["stages"][0]["frozen"], nlohmann::json::array({"phototaxis"}));
    EXPECT_EQ(readJson(dir / "child" / "manifest.json")["baseLayers"].size(), 1u);
    // The frozen layer goes through the whole job unchanged (the final controller's phototaxis layer).
    EXPECT_EQ(readJson(dir / "child" / "run-000" / "layer-phototaxis.json")["synapses"], donor["synapses"]);
}

TEST(EvolveCli, PlotDrawsTheFiguresAndSaysSoWhenGnuplotIsMissing)
{
    const fs::path dir = scratch("plot");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 2 --out job --quiet").status, 0);
    const Result noGnuplot = run(dir, "PATH=/nonexistent " + kPlot + " job");
    EXPECT_EQ(noGnuplot.status, 0) << noGnuplot.err;
    EXPECT_NE(noGnuplot.out.find("gnuplot not found"), std::string::npos) << noGnuplot.out;
    EXPECT_TRUE(fs::exists(dir / "job" / "figures" / "fitness-stage-2.dat"));
    EXPECT_FALSE(fs::exists(dir / "job" / "figures" / "fitness.png"));
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
    const Result r = run(dir, kPlot + " job");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_GT(fs::file_size(dir / "job" / "figures" / "fitness.png"), 1000u);
    EXPECT_NE(slurp(dir / "job" / "figures" / "fitness.svg").find("<svg"), std::string::npos);
    EXPECT_NE(slurp(dir / "job" / "figures" / "fitness.gp").find("min-max over 2 runs"), std::string::npos);
}

// Every bad input: exit status 2, one line on stderr naming what was wrong, and no output folder.
struct BadInput {
    const char* name;
    std::string arguments;
    std::string expected;  // must appear in the message
};

class EvolveBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(EvolveBadInput, FailsWithOneLineAndWritesNothing)
{
    const BadInput& c = GetParam();
    const fs::path dir = scratch(std::string("bad-") + c.name);
    std::ofstream(dir / "malformed.json") << "{\"name\": \"x\",\n \"runs\": 2,,\n}";
    std::ofstream(dir / "unknown-key.json") << R"({"name": "x", "stages": [{"name": "p", "controller": "L1"}], "colour": 1})";
    std::ofstream(dir / "bad-layer.json") << R"({"format": "layered-evolution-layer", "name": "avoidance"})";
    std::ofstream(dir / "bad-world.json") << R"({"irRange": 4, "iRange": 3})";
    const Result r = run(dir, kEvolve + " " + c.arguments);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(count(r.err, '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("evolve: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "results"));
}

const std::string kSmall = " --generations 1 --population 6 --trials 1 --out out";

INSTANTIATE_TEST_SUITE_P(
    EveryCase, EvolveBadInput,
    ::testing::Values(
        BadInput{"unknown-flag", "--experiment layered --frobnicate 3", "frobnicate"},
        BadInput{"unknown-experiment", "--experiment nosuch" + kSmall, "nosuch"},
        BadInput{"no-source", "--runs 2", "--experiment"},
        BadInput{"missing-file", "--config missing.json" + kSmall, "missing.json"},
        BadInput{"malformed-json", "--config malformed.json" + kSmall, "line 2"},
        BadInput{"unknown-key-in-file", "--config unknown-key.json" + kSmall, "colour"},
        BadInput{"unknown-set-key", "--experiment layered --set ga.populaton=4" + kSmall, "ga.populaton"},
        BadInput{"set-without-value", "--experiment layered --set ga.population" + kSmall, "ga.population"},
        BadInput{"odd-population", "--experiment layered --generations 1 --population 5 --out out", "ga.population"},
        BadInput{"mutation-rate-range", "--experiment layered --mutation-rate 1.5 --out out", "mutationRate"},
        // Not blamed on the next setting (stages.0.generations) or the document: NaN has no JSON form.
        BadInput{"mutation-rate-nan", "--experiment layered --mutation-rate nan --generations 2 --out out",
                 "evolve: --mutation-rate nan: expected a finite number in [0, 1]"},
        BadInput{"mutation-rate-infinite", "--experiment layered --mutation-rate inf --out out",
                 "evolve: --mutation-rate inf: expected a finite number in [0, 1]"},
        BadInput{"not-a-number", "--experiment layered --runs many --out out", "--runs"},
        BadInput{"zero-threads", "--experiment layered --threads 0 --out out", "--threads"},
        BadInput{"zero-generations", "--experiment layered --generations 0 --out out", "generations"},
        BadInput{"missing-layer-file", "--experiment layered --base-layers nolayer.json" + kSmall, "nolayer.json"},
        BadInput{"malformed-layer-file", "--experiment layered --base-layers bad-layer.json" + kSmall, "bad-layer.json"},
        BadInput{"unwritable-out", "--experiment layered --generations 1 --population 6 --trials 1 --out /dev/null/out",
                 "/dev/null/out"},
        BadInput{"unknown-world", "--experiment layered --world spec-v3" + kSmall, "--world spec-v3: neither an embedded"},
        BadInput{"bad-world-file", "--experiment layered --world bad-world.json" + kSmall, "bad-world.json: iRange: unknown key"},
        BadInput{"resume-with-world", "--resume . --world spec-v2", "--world"},
        BadInput{"resume-with-flags", "--resume . --runs 3", "--runs"},
        BadInput{"resume-missing", "--resume nofolder", "nofolder"},
        BadInput{"unknown-distribution", "--experiment layered --distribute ranks" + kSmall,
                 "--distribute ranks: expected auto, runs or genomes"},
        BadInput{"malformed-kill-hook", "--experiment layered --kill-rank-after-batches 0:2" + kSmall,
                 "--kill-rank-after-batches 0:2: expected RANK:N"}),
    [](const ::testing::TestParamInfo<BadInput>& param) {
        std::string name = param.param.name;
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    });

TEST(EvolveCli, LayerFilesThatDoNotFitTheControllerAreRefusedNamingFileAndLayer)
{
    const fs::path dir = scratch("misfit-layers");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out donor --quiet").status, 0);
    // No layer named 'avoidance' in the first stage's controller (L1).
    const Result noSuch = run(dir, kEvolve + kTiny + " --out out --base-layers donor/run-000/layer-avoidance.json");
    EXPECT_EQ(noSuch.status, 2);
    EXPECT_NE(noSuch.err.find("layer-avoidance.json"), std::string::npos) << noSuch.err;
    EXPECT_NE(noSuch.err.find("'avoidance'"), std::string::npos) << noSuch.err;
    EXPECT_EQ(count(noSuch.err, '\n'), 1);
    // The right name with another shape: the learning layer (3/2/1) renamed to 'phototaxis' (L1 is 3/3/2).
    nlohmann::json renamed = readJson(dir / "donor" / "run-000" / "layer-learning.json");
    renamed["name"] = "phototaxis";
    std::ofstream(dir / "renamed.json") << renamed.dump();
    const Result misfit = run(dir, kEvolve + kTiny + " --out out --base-layers renamed.json");
    EXPECT_EQ(misfit.status, 2);
    EXPECT_NE(misfit.err.find("renamed.json"), std::string::npos) << misfit.err;
    EXPECT_NE(misfit.err.find("shape"), std::string::npos) << misfit.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(EvolveCli, SeveralSrunTasksWithoutMpiAreRefusedRatherThanWritingOneFolderNTimes)
{
    const fs::path dir = scratch("srun-tasks");
    const Result r = run(dir, "SLURM_STEP_NUM_TASKS=4 " + kEvolve + kTiny + " --runs 1 --out out");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("evolve: started as one of 4 tasks (SLURM_STEP_NUM_TASKS)", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    const Result one = run(dir, "SLURM_STEP_NUM_TASKS=1 " + kEvolve + kTiny + " --runs 1 --out out --quiet");
    EXPECT_EQ(one.status, 0) << one.err;
}

TEST(EvolveCli, ANonEmptyOutputFolderIsRefusedUnlessForced)
{
    const fs::path dir = scratch("existing");
    fs::create_directories(dir / "out");
    std::ofstream(dir / "out" / "notes.txt") << "keep me";
    const Result refused = run(dir, kEvolve + kTiny + " --runs 1 --out out");
    EXPECT_EQ(refused.status, 2);
    EXPECT_NE(refused.err.find("--out out: folder exists and is not empty; use --resume DIR to continue it or --force to overwrite"),
              std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "manifest.json"));
    const Result forced = run(dir, kEvolve + kTiny + " --runs 1 --out out --force --quiet");
    EXPECT_EQ(forced.status, 0) << forced.err;
    EXPECT_TRUE(fs::exists(dir / "out" / "manifest.json"));
    EXPECT_EQ(slurp(dir / "out" / "notes.txt"), "keep me");  // --force removes only what a job writes
}

} // namespace
