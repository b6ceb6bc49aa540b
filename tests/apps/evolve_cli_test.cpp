// tests/apps/evolve_cli_test.cpp: evolve and plot as a user runs them: the output-folder contract, resume,
// determinism across thread counts, and one test per bad-input case (exit 2, one line, no files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::lines;
using testing_support::slurp;
using testing_support::temporariesIn;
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
    for (const char* name :
         {"incremental", "layered", "merging", "merging-connections", "modularised", "modularised-learning",
          "monolithic", "monolithic-biased", "monolithic-phototaxis", "monolithic-phototaxis-obstacles",
          "stack-l1l3-layered", "stack-l1l3-all-at-once", "stack-escape-layered", "stack-escape-all-at-once"})
        EXPECT_NE(r.out.find(std::string(name) + " "), std::string::npos) << name;
    EXPECT_NE(r.out.find("3.2.4"), std::string::npos);
    const std::vector<std::string> rows = lines(r.out);
    ASSERT_EQ(rows.size(), 14u);
    // In the paper's order (by experiment ID), not by name.
    std::vector<std::string> ids;
    for (const std::string& row : rows) {
        std::istringstream fields(row);
        std::string name, id;
        fields >> name >> id;
        ids.push_back(id);
    }
    EXPECT_EQ(ids,
              (std::vector<std::string>{"E1", "E1b", "E1c", "E1d", "E2", "E3", "E4", "E5", "E6a", "E6b", "S1", "S1c",
                                        "S2", "S2c"}));
}

TEST(EvolveCli, DryRunPrintsTheResolvedConfigurationAndWritesNothing)
{
    const fs::path dir = scratch("dry-run");
    const Result r = run(dir,
                         kEvolve +
                             " --experiment layered --generations 7 --runs 3 --set ga.mutationRate=0.02"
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
    EXPECT_EQ(version.out,
              "evolve " + manifest["programVersion"].get<std::string>() + " (commit " +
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
    const Result r = run(dir,
                         kEvolve +
                             " --experiment layered --runs 1 --population 6 --trials 1 --no-plot --set "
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
        EXPECT_EQ(withoutSeconds(dir / "whole" / runDir / "generations.csv"),
                  withoutSeconds(dir / "cut" / runDir / "generations.csv"));
        EXPECT_EQ(slurp(dir / "whole" / runDir / "best.json"), slurp(dir / "cut" / runDir / "best.json"));
        EXPECT_EQ(slurp(dir / "whole" / runDir / "layer-learning.json"),
                  slurp(dir / "cut" / runDir / "layer-learning.json"));
    }
    EXPECT_EQ(slurp(dir / "whole" / "summary.json"), slurp(dir / "cut" / "summary.json"));
    EXPECT_EQ(readJson(dir / "cut" / "manifest.json")["resumes"].size(), 1u);
}

TEST(EvolveCli, RunsSideBySideGiveTheSameResultsAsOneAfterAnother)
{
    const fs::path dir = scratch("threads");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 1 --out serial --quiet").status, 0);
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 2 --out side-by-side --quiet").status,
              0);  // 3 runs >= 2 threads
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 4 --out pool --quiet").status,
              0);  // 3 runs < 4: thread pool
    for (const char* other : {"side-by-side", "pool"}) {
        for (const char* runDir : {"run-000", "run-001", "run-002"}) {
            EXPECT_EQ(withoutSeconds(dir / "serial" / runDir / "generations.csv"),
                      withoutSeconds(dir / other / runDir / "generations.csv"))
                << other << " " << runDir;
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
    const Result r =
        run(dir, kEvolve + kTiny + " --runs 1 --out child --quiet --seed 99 --base-layers " + layer.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json donor = readJson(layer);
    const nlohmann::json best = readJson(dir / "child" / "run-000" / "stage-0-best.json");
    EXPECT_EQ(best["frozen"], nlohmann::json::array({"phototaxis"}));
    EXPECT_EQ(readJson(dir / "child" / "manifest.json")["experiment"]["stages"][0]["frozen"],
              nlohmann::json::array({"phototaxis"}));
    EXPECT_EQ(readJson(dir / "child" / "manifest.json")["baseLayers"].size(), 1u);
    // The frozen layer goes through the whole job unchanged (the final controller's phototaxis layer).
    EXPECT_EQ(readJson(dir / "child" / "run-000" / "layer-phototaxis.json")["synapses"], donor["synapses"]);
}

TEST(EvolveCli, BaseLayersThatFreezeAWholeStageSkipIt)
{
    // The first stage's controller is L1 alone: with L1 given, every genome is the same and nothing is mutable,
    // so the stage is skipped (docs/REFERENCE.md, --base-layers) instead of evaluating clones for its generations.
    const fs::path dir = scratch("base-layers-skip");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out donor --quiet").status, 0);
    const fs::path layer = dir / "donor" / "run-000" / "layer-phototaxis.json";
    const Result r = run(dir, kEvolve + kTiny + " --runs 1 --out child --seed 99 --base-layers " + layer.string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("run 0 stage 0 'phototaxis' done after 0 generations"), std::string::npos) << r.err;
    std::vector<int> rowsPerStage(3, 0);
    const std::vector<std::string> rows = lines(slurp(dir / "child" / "run-000" / "generations.csv"));
    for (std::size_t i = 1; i < rows.size(); ++i)
        ++rowsPerStage.at(static_cast<std::size_t>(std::stoi(rows[i].substr(rows[i].find(',') + 1))));
    EXPECT_EQ(rowsPerStage, (std::vector<int>{0, 2, 2}));
    // The stage's result is the given layer, scored and re-tested as usual.
    const nlohmann::json donor = readJson(layer);
    const nlohmann::json stage0 = readJson(dir / "child" / "run-000" / "stage-0-best.json");
    EXPECT_EQ(stage0["genome"]["layers"][0]["synapses"], donor["synapses"]);
    EXPECT_EQ(stage0["trials"].size(), 2u);
    const nlohmann::json summary = readJson(dir / "child" / "summary.json");
    EXPECT_NE(summary.dump().find("\"generations\":0"), std::string::npos) << summary.dump().substr(0, 400);
    // The later stages ran their generations over it, and the final controller carries it unchanged.
    EXPECT_EQ(readJson(dir / "child" / "run-000" / "layer-phototaxis.json")["synapses"], donor["synapses"]);
    EXPECT_TRUE(fs::exists(dir / "child" / "run-000" / "stage-2-best.json"));
    // A resume of the finished job changes nothing; the same job again gives the same files.
    const Result again = run(dir, kEvolve + kTiny + " --runs 1 --out child2 --seed 99 --base-layers " + layer.string());
    ASSERT_EQ(again.status, 0) << again.err;
    for (const char* file :
         {"run-000/stage-0-best.json", "run-000/best.json", "summary.csv", "run-000/checkpoint.json"})
        EXPECT_EQ(slurp(dir / "child" / file), slurp(dir / "child2" / file)) << file;
    EXPECT_EQ(withoutSeconds(dir / "child" / "run-000" / "generations.csv"),
              withoutSeconds(dir / "child2" / "run-000" / "generations.csv"));
}

TEST(EvolveCli, AJobWhoseEveryStageIsSkippedIsAFinishedJobLikeAnyOther)
{
    const std::string mono = " --experiment monolithic-phototaxis --runs 1 --generations 2 --population 6 --trials 2"
                             " --set stages.0.task.steps=40 --set stages.0.retests.0.trials=5 --no-report";
    const fs::path dir = scratch("base-layers-skip-all");
    ASSERT_EQ(run(dir, kEvolve + mono + " --no-plot --quiet --out donor").status, 0);
    const Result r = run(dir, kEvolve + mono + " --out job --base-layers donor/run-000/layer-mono.json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("run 0 stage 0 'photo-free' done after 0 generations"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("figures: none (no generation was run: every stage was skipped)"), std::string::npos) << r.out;
    // A header and no row; a checkpoint, so --resume sees a finished run.
    EXPECT_EQ(lines(slurp(dir / "job" / "run-000" / "generations.csv")).size(), 1u);
    ASSERT_TRUE(fs::exists(dir / "job" / "run-000" / "checkpoint.json"));
    const std::string best = slurp(dir / "job" / "run-000" / "best.json");
    const Result resumed = run(dir, kEvolve + " --resume job --no-plot --no-report");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(slurp(dir / "job" / "run-000" / "best.json"), best);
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

// gnuplot as on a full disk: a wrapper first on PATH runs the real one with writes capped at 4 KB
// (RLIMIT_FSIZE with SIGXFSZ ignored: a write beyond fails with EFBIG). Returns the PATH prefix.
std::string fullDiskGnuplot(const fs::path& dir)
{
    const Result which = run(dir, "command -v gnuplot");
    std::string real = which.out.substr(0, which.out.find('\n'));
    fs::create_directories(dir / "full-disk-bin");
    testing_support::spit(dir / "full-disk-bin" / "gnuplot",
                          "#!/bin/sh\ntrap '' XFSZ\nulimit -f 8\nexec '" + real + "' \"$@\"\n");
    fs::permissions(dir / "full-disk-bin" / "gnuplot", fs::perms::owner_all);
    return "PATH=" + (dir / "full-disk-bin").string() + ":$PATH ";
}

TEST(EvolveCli, FiguresOnAFullDiskFailWithAnErrorAndInstallNothing)
{
    // Before, plot and evolve said "figures: ..." and exited 0 with a truncated fitness.png and an empty
    // fitness.svg in place.
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
    const fs::path dir = scratch("plot-full-disk");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 2 --out job --quiet --no-report").status, 0);
    ASSERT_EQ(run(dir, kPlot + " job").status, 0);
    const fs::path figures = dir / "job" / "figures";
    const std::string png = slurp(figures / "fitness.png"), svg = slurp(figures / "fitness.svg");
    const std::string full = fullDiskGnuplot(dir);

    const Result plot = run(dir, full + kPlot + " job");
    EXPECT_EQ(plot.status, 2) << plot.out;
    EXPECT_EQ(plot.err.rfind("plot: figures: ", 0), 0u) << plot.err;
    EXPECT_NE(plot.err.find("no figure was installed (draw them again with `plot job`)"), std::string::npos)
        << plot.err;
    EXPECT_EQ(count(plot.err, '\n'), 1) << plot.err;
    EXPECT_EQ(slurp(figures / "fitness.png"), png);  // the last good figures stay
    EXPECT_EQ(slurp(figures / "fitness.svg"), svg);
    EXPECT_EQ(temporariesIn(figures), std::vector<std::string>{});

    // evolve: the job is complete (summary, report), the figures' failure is one line and exit status 2.
    const std::string plotted = kTiny.substr(0, kTiny.rfind(" --no-plot"));
    const Result evolve = run(dir, full + kEvolve + plotted + " --runs 2 --out job2 --quiet");
    EXPECT_EQ(evolve.status, 2) << evolve.err;
    EXPECT_EQ(evolve.err.rfind("evolve: figures: ", 0), 0u) << evolve.err;
    EXPECT_EQ(count(evolve.err, '\n'), 1) << evolve.err;
    EXPECT_TRUE(fs::exists(dir / "job2" / "summary.json"));
    EXPECT_TRUE(fs::exists(dir / "job2" / "report.html"));
    EXPECT_NE(evolve.out.find("results: job2"), std::string::npos) << evolve.out;
    EXPECT_FALSE(fs::exists(dir / "job2" / "figures" / "fitness.png"));
    EXPECT_FALSE(fs::exists(dir / "job2" / "figures" / "fitness.svg"));
    EXPECT_EQ(temporariesIn(dir / "job2" / "figures"), std::vector<std::string>{});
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
    std::ofstream(dir / "unknown-key.json")
        << R"({"name": "x", "stages": [{"name": "p", "controller": "L1"}], "colour": 1})";
    std::ofstream(dir / "bad-layer.json") << R"({"format": "layered-evolution-layer", "name": "avoidance"})";
    std::ofstream(dir / "bad-world.json") << R"({"irRange": 4, "iRange": 3})";
    std::ofstream(dir / "controller.json")
        << R"({"format": "layered-evolution-controller", "version": 1, "fitness": 0.5})";
    std::ofstream(dir / "layer.json") << R"({"format": "layered-evolution-layer", "version": 1, "name": "avoidance"})";
    std::ofstream(dir / "experiment.json") << R"({"name": "x", "stages": [{"name": "p", "controller": "L1"}]})";
    std::ofstream(dir / "huge.json") << R"({"format": "layered-evolution-layer", "pad": ")";
    fs::resize_file(dir / "huge.json", 100u << 20);  // sparse: 100 MiB a reader would read, no disk used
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
        BadInput{"malformed-layer-file", "--experiment layered --base-layers bad-layer.json" + kSmall,
                 "bad-layer.json"},
        BadInput{"unwritable-out", "--experiment layered --generations 1 --population 6 --trials 1 --out /dev/null/out",
                 "/dev/null/out"},
        BadInput{"unknown-world", "--experiment layered --world spec-v3" + kSmall,
                 "--world spec-v3: neither an embedded"},
        BadInput{"bad-world-file", "--experiment layered --world bad-world.json" + kSmall,
                 "bad-world.json: iRange: unknown key"},
        BadInput{"resume-with-world", "--resume . --world spec-v2", "--world"},
        BadInput{"resume-with-flags", "--resume . --runs 3", "--runs"},
        BadInput{"resume-missing", "--resume nofolder", "nofolder"},
        BadInput{"unknown-distribution", "--experiment layered --distribute ranks" + kSmall,
                 "--distribute ranks: expected auto, runs or genomes"},
        BadInput{"malformed-kill-hook", "--experiment layered --kill-rank-after-batches 0:2" + kSmall,
                 "--kill-rank-after-batches 0:2: expected RANK:N"},
        // A file of the wrong kind is named as such, not by its first key the reader does not know.
        BadInput{"controller-as-experiment", "--config controller.json" + kSmall,
                 "evolve: controller.json: this is a controller file; expected an experiment file"},
        BadInput{"layer-as-world", "--experiment layered --world layer.json" + kSmall,
                 "layer.json: this is a layer file; expected a world profile"},
        BadInput{"experiment-as-layer", "--experiment layered --base-layers experiment.json" + kSmall,
                 "experiment.json: this is an experiment file; expected a layer file"},
        BadInput{"controller-as-layer", "--experiment layered --base-layers controller.json" + kSmall,
                 "controller.json: this is a controller file; expected a layer file"},
        // Names written into the CSVs (stage and re-test names) and the default folder (the experiment's):
        // refused at validation, before the job runs and writes CSVs a reader splits wrongly.
        BadInput{
            "stage-name-comma", "--experiment layered --set 'stages.0.name=photo,taxis'" + kSmall,
            "stages[0].name = \"photo,taxis\": expected a name without commas, double quotes or control characters"},
        BadInput{"stage-name-quote", "--experiment layered --set 'stages.1.name=say \"hi\"'" + kSmall,
                 "stages[1].name = \"say \"hi\"\": expected a name without commas"},
        BadInput{"stage-name-newline", "--experiment layered --set 'stages.2.name=two\nlines'" + kSmall,
                 "stages[2].name = \"two\\nlines\": expected a name without commas"},
        BadInput{"retest-name-comma", "--experiment layered --set 'stages.1.retests.1.name=a,b'" + kSmall,
                 "stages[1].retests[1].name = \"a,b\""},
        BadInput{"unsafe-experiment-name",
                 "--experiment layered --set name=../../escaped --generations 1 --population 6 --trials 1",
                 "name = \"../../escaped\": expected letters, digits, '.', '_' and '-', not starting with '.'"},
        BadInput{"hidden-experiment-name", "--experiment layered --set name=.hidden" + kSmall, "name = \".hidden\""},
        // Worlds that can never be placed: refused by a trial placement of every task before the folder exists.
        BadInput{"robot-too-large", "--experiment layered --set world.robotRadius=60" + kSmall,
                 "stages[0] 'phototaxis'.task: world placement: could not place the robot"},
        BadInput{"too-many-obstacles", "--experiment layered --set stages.1.task.obstacles=1000" + kSmall,
                 "stages[1] 'avoidance'.task: world placement: could not place 1000 obstacles"},
        BadInput{"retest-too-many-obstacles",
                 "--experiment layered --set stages.2.retests.0.task.obstacles=1000" + kSmall,
                 "stages[2] 'learning'.retests[0] 'learning'.task: world placement: could not place 1000 obstacles"},
        BadInput{"light-separation-9000", "--experiment layered --set world.lightSeparation=9000" + kSmall,
                 "stages[0] 'phototaxis'.task: world placement: could not place the lights"},
        BadInput{"robot-clearance-9000", "--experiment layered --set world.robotClearance=9000" + kSmall,
                 "world placement: could not place the robot"},
        // Physical ranges (world_config.h): before them 1e39 was accepted and asserted inside Box2D (exit 134,
        // a folder left), and 2^31 - 1 substeps or iterations hung the job.
        // Refused by its size before a byte is read (before: read and parsed whole, about 8 bytes of memory a byte).
        BadInput{"huge-layer-file", "--experiment layered --base-layers huge.json" + kSmall,
                 "--base-layers huge.json: 104857600 bytes, more than the 16777216 a layer file may have"},
        BadInput{"huge-experiment-file", "--config huge.json" + kSmall,
                 "huge.json: 104857600 bytes, more than the 16777216 an experiment file may have"},
        BadInput{"arena-width-1e39", "--experiment layered --set world.arenaWidth=1e39" + kSmall,
                 "world.arenaWidth: expected a number in [0.1, 10000] cm, got 1e+39"},
        BadInput{"light-separation-1e308", "--experiment layered --set world.lightSeparation=1e308" + kSmall,
                 "world.lightSeparation: expected a number in [0, 10000] cm, got 1e+308"},
        BadInput{"substeps-2e31", "--experiment layered --set world.physicsSubsteps=2147483647" + kSmall,
                 "world.physicsSubsteps: expected a whole number in [1, 1000], got 2147483647"},
        BadInput{"velocity-iterations-2e31", "--experiment layered --set world.velocityIterations=2147483647" + kSmall,
                 "world.velocityIterations: expected a whole number in [1, 1000], got 2147483647"},
        // Each solver field in range, their product (the work of one control step) not: before, 6 evaluations took
        // over 60 s. placementAttempts = 10^6 with a separation no arena allows took 24.6 s before its refusal.
        BadInput{"solver-work-1000-cubed",
                 "--experiment layered --set world.physicsSubsteps=1000 --set world.velocityIterations=1000 "
                 "--set world.positionIterations=1000" +
                     kSmall,
                 "world.physicsSubsteps × (world.velocityIterations + world.positionIterations): expected at most 2000 "
                 "solver passes a control step, got 1000 × (1000 + 1000) = 2000000"},
        BadInput{"placement-attempts-1e6", "--experiment layered --set world.placementAttempts=1000000" + kSmall,
                 "world.placementAttempts: expected a whole number in [1, 10000], got 1000000"},
        BadInput{"stop-rule-generations-2e31",
                 "--experiment layered --set 'stages.0.stopRule={\"threshold\": 1, \"generations\": 2147483647}'" +
                     kSmall,
                 "stopRule.generations: expected a whole number in [1, 1000000], got 2147483647"}),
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
    EXPECT_NE(refused.err.find(
                  "--out out: folder exists and is not empty; use --resume DIR to continue it or --force to overwrite"),
              std::string::npos)
        << refused.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "manifest.json"));
    const Result forced = run(dir, kEvolve + kTiny + " --runs 1 --out out --force --quiet");
    EXPECT_EQ(forced.status, 0) << forced.err;
    EXPECT_TRUE(fs::exists(dir / "out" / "manifest.json"));
    EXPECT_EQ(slurp(dir / "out" / "notes.txt"), "keep me");  // --force removes only what a job writes
}

TEST(EvolveCli, AnUnsafeExperimentNameWritesNothingOutsideResults)
{
    // Before, results/<name>-<time> with name "../../escaped" was a folder beside the working directory.
    const fs::path dir = scratch("unsafe-name");
    fs::create_directories(dir / "work");
    const Result r = run(dir / "work",
                         kEvolve +
                             " --experiment layered --set name=../../escaped --generations 1 --population 6"
                             " --trials 1 --no-plot --no-report --quiet");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("evolve: --experiment layered with the command line's settings: name = \"../../escaped\""),
              std::string::npos)
        << r.err;
    for (const fs::path& folder : {dir, dir / "work"})
        for (const fs::directory_entry& e : fs::directory_iterator(folder))
            EXPECT_EQ(e.path().filename().string().find("escaped"), std::string::npos) << e.path();
    EXPECT_FALSE(fs::exists(dir / "work" / "results"));
}

TEST(EvolveCli, ForceRemovesOnlyWhatAJobWrote)
{
    const fs::path dir = scratch("force-only-ours");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out out --quiet").status, 0);
    // A user's files beside the job's: a folder that starts like a run's, a temporary-looking file, notes in figures/
    // are the job's to remove, notes beside them are not.
    fs::create_directories(dir / "out" / "run-notes");
    testing_support::spit(dir / "out" / "run-notes" / "todo.txt", "keep me");
    testing_support::spit(dir / "out" / "data.tmp.1", "keep me too");
    testing_support::spit(dir / "out" / "run-000" / "notes.tmp.2",
                          "mine? no: inside a run folder, which --force replaces");
    testing_support::spit(dir / "out" / "manifest.json.tmp.12345", "a killed writer's temporary");
    testing_support::spit(dir / "out" / "run-7", "a file, not a run folder");
    const Result forced = run(dir, kEvolve + kTiny + " --runs 1 --out out --force --quiet");
    ASSERT_EQ(forced.status, 0) << forced.err;
    EXPECT_EQ(slurp(dir / "out" / "run-notes" / "todo.txt"), "keep me");
    EXPECT_EQ(slurp(dir / "out" / "data.tmp.1"), "keep me too");
    EXPECT_EQ(slurp(dir / "out" / "run-7"), "a file, not a run folder");
    EXPECT_FALSE(fs::exists(dir / "out" / "manifest.json.tmp.12345"));
    EXPECT_FALSE(fs::exists(dir / "out" / "run-000" / "notes.tmp.2"));
    EXPECT_TRUE(fs::exists(dir / "out" / "run-000" / "best.json"));
}

TEST(EvolveCli, ARefusedForkLeavesNothingAndSaysWhy)
{
    const fs::path dir = scratch("fork-refused");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out source --quiet --no-report").status, 0);
    const auto expectRefused = [&](const std::string& flags, const std::string& expected) {
        const Result r = run(dir, kEvolve + kTiny + " --runs 1 --out out --quiet " + flags);
        EXPECT_EQ(r.status, 2) << flags << ": " << r.err;
        EXPECT_EQ(count(r.err, '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << flags << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "out")) << flags << ": a refused fork leaves no folder (it left a manifest)";
    };
    // Before: "can take over 0 stage(s) (the experiments share 0), asked for 0", after the manifest was written.
    expectRefused(
        "--fork-from source --seed 99",
        "evolve: --fork-from source: nothing to take over: the experiments differ at seed (1 in the source, 99 here)");
    expectRefused("--fork-from source --set stages.0.task.steps=41",
                  "nothing to take over: the experiments differ at stages.0.task.steps (40 in the source, 41 here)");
    expectRefused("--fork-from source --fork-stages 3",
                  "--fork-from source: --fork-stages 3: expected 1..2 (the experiments share 3 stage(s)");
    expectRefused("--fork-from nosuch", "nosuch");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --out unfinished --quiet --stop-after-generations 2").status, 3);
    expectRefused("--fork-from unfinished", "--fork-from unfinished: the job has not finished");
    // The fork that can be made: the last stage run again from the first two ends where the source did.
    const Result fork = run(dir, kEvolve + kTiny + " --runs 1 --out out --quiet --no-report --fork-from source");
    ASSERT_EQ(fork.status, 0) << fork.err;
    EXPECT_EQ(slurp(dir / "out" / "run-000" / "best.json"), slurp(dir / "source" / "run-000" / "best.json"));
}

}  // namespace
