// tests/storage/census_files_test.cpp: generations.csv's versions as a job writes and resumes them (csv_reporter.h,
// generationsCsvJobVersion) and retests-by-generation.csv (retests_csv.h): fresh, interrupted and resumed, threads.
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "file_test_support.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/csv_reporter.h"
#include "storage/experiment_file.h"
#include "storage/generations_csv.h"
#include "storage/job.h"
#include "storage/output_folder.h"
#include "storage/retests_csv.h"
#include "support/tiny_layered.h"

namespace storage {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

fs::path scratch(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-census-files-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// The tiny three-stage layered job, 2 runs, re-tests in stages 1 and 2.
ExperimentConfig tinyJob(std::vector<int> retestAt)
{
    ExperimentConfig experiment = testing_support::tinyLayered("tiny-census-job",
                                                               {.seed = 5,
                                                                .runs = 2,
                                                                .population = 6,
                                                                .trials = 2,
                                                                .generations = 4,
                                                                .steps = 30,
                                                                .learningSteps = 40,
                                                                .retestTrials = 6});
    Retest avoidance;
    avoidance.name = "photo-obstacles";
    avoidance.task = experiment.stages[1].task;
    avoidance.trials = 5;
    experiment.stages[1].retests.push_back(avoidance);
    experiment.retestAt = std::move(retestAt);
    experiment.validate();
    return experiment;
}

// A file's lines with each line's field `drop` (0-based) removed: generations.csv's seconds, the one timing column.
std::string withoutField(const fs::path& csv, std::size_t drop)
{
    std::istringstream in(readFile(csv.string()));
    std::string result;
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> fields = splitCsvLine(line, csv.string());
        if (drop < fields.size()) fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(drop));
        for (std::size_t i = 0; i < fields.size(); ++i) result += (i ? "," : "") + csvField(fields[i]);
        result += "\n";
    }
    return result;
}
constexpr std::size_t kSecondsField = 18;  // version 2's last

bool runAll(const ExperimentConfig& experiment, const fs::path& dir, JobOptions options = {})
{
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    return runJob(experiment, dir.string(), states, options);
}

TEST(RetestsByGeneration, AnInterruptedJobResumedWritesWhatAnUninterruptedOneDoesAtAnyThreadCount)
{
    const ExperimentConfig experiment = tinyJob({0, 2, 3});
    const fs::path reference = scratch("reference");
    ASSERT_TRUE(runAll(experiment, reference));
    // Stages 1 and 2 have 1 re-test each (stage 0 none), retestAt lists 3 generations: 3 + 3 rows after the header.
    const std::string retests = readFile((reference / "run-000" / "retests-by-generation.csv").string());
    EXPECT_EQ(retests.substr(0, retests.find('\n')), retestsCsvHeader());
    EXPECT_EQ(std::count(retests.begin(), retests.end(), '\n'), 1 + 6);
    EXPECT_NE(retests.find("\n1,avoidance,0,photo-obstacles,5,"), std::string::npos);
    EXPECT_NE(retests.find("\n2,learning,3,learning,6,"), std::string::npos);
    // The last generation's row is the final re-test: its mean is the summary's.
    const fs::path csv = reference / "run-000" / "generations.csv";
    EXPECT_EQ(readFile(csv.string()).substr(0, generationsCsvHeader().size()), generationsCsvHeader());

    const fs::path interrupted = scratch("interrupted");
    // Run 0 (12 generations) stopped in stage 0, in stage 1, then finished and run 1 stopped in its stage 0.
    for (const int stopAfter : {3, 5, 7}) {
        JobOptions stop;
        stop.stopAfterGenerations = stopAfter;
        ASSERT_FALSE(runAll(experiment, interrupted, stop));
    }
    // As if killed after the rows of the next generation were written but before its checkpoint.
    const fs::path cut = interrupted / "run-001" / "retests-by-generation.csv";
    const std::string partial = readFile(cut.string());
    ASSERT_EQ(partial, retestsCsvHeader() + "\n");  // stage 0 has no re-test
    writeFileAtomic(cut.string(), partial + "1,avoidance,0,photo-obstacles,5,0.5\n1,avoid");
    ASSERT_TRUE(runAll(experiment, interrupted));

    JobOptions two;
    two.threads = 2;
    const fs::path threaded = scratch("threaded");
    ASSERT_TRUE(runAll(experiment, threaded, two));
    JobOptions twoPerRun;  // one run: the generation's trials split over 2 threads
    twoPerRun.threads = 2;
    for (const fs::path& dir : {interrupted, threaded}) {
        for (const char* run : {"run-000", "run-001"}) {
            EXPECT_EQ(readFile((dir / run / "retests-by-generation.csv").string()),
                      readFile((reference / run / "retests-by-generation.csv").string()))
                << dir << " " << run;
            EXPECT_EQ(withoutField(dir / run / "generations.csv", kSecondsField),
                      withoutField(reference / run / "generations.csv", kSecondsField))
                << dir << " " << run;
        }
    }
    ExperimentConfig oneRun = experiment;
    oneRun.runs = 1;
    const fs::path a = scratch("one-run-serial"), b = scratch("one-run-pool");
    ASSERT_TRUE(runAll(oneRun, a));
    ASSERT_TRUE(runAll(oneRun, b, twoPerRun));
    EXPECT_EQ(readFile((a / "run-000" / "retests-by-generation.csv").string()),
              readFile((b / "run-000" / "retests-by-generation.csv").string()));
    EXPECT_EQ(withoutField(a / "run-000" / "generations.csv", kSecondsField),
              withoutField(b / "run-000" / "generations.csv", kSecondsField));
}

TEST(RetestsByGeneration, NoneListedNoFileAndTheOtherFilesAsWithout)
{
    const fs::path without = scratch("without");
    ASSERT_TRUE(runAll(tinyJob({}), without));
    EXPECT_FALSE(fs::exists(without / "run-000" / "retests-by-generation.csv"));
    const fs::path with = scratch("with");
    ASSERT_TRUE(runAll(tinyJob({1}), with));
    EXPECT_TRUE(fs::exists(with / "run-000" / "retests-by-generation.csv"));
    for (const char* run : {"run-000", "run-001"}) {
        EXPECT_EQ(withoutField(without / run / "generations.csv", kSecondsField),
                  withoutField(with / run / "generations.csv", kSecondsField));
        for (const char* file : {"stage-0-best.json", "stage-1-best.json", "stage-2-best.json"}) {
            // The recorded experiment differs (retestAt); the genome and its results do not.
            const ControllerFile a = loadController((without / run / file).string());
            const ControllerFile b = loadController((with / run / file).string());
            EXPECT_EQ(a.genome, b.genome) << run << " " << file;
            EXPECT_EQ(a.fitness, b.fitness) << run << " " << file;
        }
    }
    // The experiment file: read, written only when set.
    EXPECT_FALSE(toJson(tinyJob({})).contains("retestAt"));
    EXPECT_EQ(toJson(tinyJob({0, 3}))["retestAt"], nlohmann::json::parse("[0, 3]"));
}

TEST(RetestsByGeneration, AFileThatCannotBeContinuedIsRefusedNamingIt)
{
    const ExperimentConfig experiment = tinyJob({0, 1});
    const fs::path dir = scratch("refuse");
    JobOptions stop;
    stop.stopAfterGenerations = 6;  // run 0 in stage 1, with 2 rows written
    ASSERT_FALSE(runAll(experiment, dir, stop));
    const std::string path = (dir / "run-000" / "retests-by-generation.csv").string();
    const std::string text = readFile(path);
    ASSERT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 2);
    writeFileAtomic(path, text.substr(0, text.rfind('\n', text.size() - 2) + 1));
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    EXPECT_EQ(storage_test::errorOf([&] { runJob(experiment, dir.string(), states, JobOptions{}); }),
              path +
                  ": holds 1 complete rows, expected at least 2 (the re-tests its run's checkpoint records); the run "
                  "cannot be continued");
}

TEST(RetestsByGeneration, AForkTakesOverTheSourcesRowsOfTheSharedStages)
{
    const ExperimentConfig experiment = tinyJob({0, 3});
    const fs::path scratchDir = scratch("fork-scratch");
    ASSERT_TRUE(runAll(experiment, scratchDir));
    const fs::path forked = scratch("fork");
    std::vector<RunState> states = forkRuns(experiment, scratchDir.string(), experiment, 2, forked.string());
    ASSERT_TRUE(runJob(experiment, forked.string(), states, JobOptions{}));
    for (const char* run : {"run-000", "run-001"})
        EXPECT_EQ(readFile((forked / run / "retests-by-generation.csv").string()),
                  readFile((scratchDir / run / "retests-by-generation.csv").string()));
    // Another retestAt is another job: nothing to take over.
    EXPECT_EQ(sharedStages(experiment, tinyJob({0})), 0);
}

TEST(RetestAtKey, IsSetByDashDashSetReadBackAndValidatedNamingTheKey)
{
    nlohmann::json doc = toJson(tinyJob({}));
    applySetting(doc, "retestAt=[0,3]");
    EXPECT_EQ(experimentFromJson(doc, "e.json").retestAt, (std::vector<int>{0, 3}));
    const auto error = [&](const std::string& setting) {
        nlohmann::json d = toJson(tinyJob({}));
        return storage_test::errorOf([&] {
            applySetting(d, setting);
            experimentFromJson(d, "e.json");
        });
    };
    EXPECT_NE(error("retestAt=[3,1]").find("retestAt[1] = 1: expected increasing generations, after 3"),
              std::string::npos);
    EXPECT_NE(error("retestAt=[4]").find("retestAt[0] = 4: expected 0..3"), std::string::npos);
    EXPECT_NE(error("retestAt=[0.5]").find("retestAt[0]"), std::string::npos);
    EXPECT_NE(error("retestAt=5").find("retestAt"), std::string::npos);
    EXPECT_NE(error("retestAt.0=5").find("--set retestAt.0"), std::string::npos);
}

TEST(GenerationsCsvVersions, AJobBegunWithVersionOneKeepsItInEveryRunAndSkipsTheCensus)
{
    const ExperimentConfig experiment = tinyJob({});
    const fs::path dir = scratch("version-1");
    JobOptions stop;
    stop.stopAfterGenerations = 5;  // run 0 in stage 1; run 1 not started
    ASSERT_FALSE(runAll(experiment, dir, stop));
    // Rewrite run 0's file as the previous version wrote it: the 16 columns, the same numbers.
    const fs::path csv0 = dir / "run-000" / "generations.csv";
    std::istringstream in(readFile(csv0.string()));
    std::string old = generationsCsvHeader(1) + "\n";
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line, generationsCsvHeader(2));
    while (std::getline(in, line)) {
        std::vector<std::string> fields = splitCsvLine(line, "row");
        ASSERT_EQ(fields.size(), 19u);
        fields.erase(fields.begin() + 15, fields.begin() + 18);  // version 2's census, before seconds
        for (std::size_t i = 0; i < fields.size(); ++i) old += (i ? "," : "") + csvField(fields[i]);
        old += "\n";
    }
    writeFileAtomic(csv0.string(), old);
    EXPECT_EQ(generationsCsvJobVersion(dir.string(), 2), 1);
    ASSERT_TRUE(runAll(experiment, dir));
    for (const char* run : {"run-000", "run-001"}) {
        const std::string text = readFile((dir / run / "generations.csv").string());
        EXPECT_EQ(text.substr(0, text.find('\n')), generationsCsvHeader(1)) << run;
        EXPECT_EQ(parseGenerationsCsv(text, run).size(), 12u) << run;
        for (const std::string& row : std::vector<std::string>{text.substr(text.find('\n') + 1)})
            EXPECT_EQ(std::count(row.begin(), row.end(), ','), 15 * 12) << run;
    }
    // The same rows as a job run in version 2 throughout, less the census.
    const fs::path fresh = scratch("version-2");
    ASSERT_TRUE(runAll(experiment, fresh));
    EXPECT_EQ(generationsCsvJobVersion(fresh.string(), 2), 2);
    for (const char* run : {"run-000", "run-001"}) {
        const std::vector<GenerationRow> a =
            parseGenerationsCsv(readFile((dir / run / "generations.csv").string()), "a");
        const std::vector<GenerationRow> b =
            parseGenerationsCsv(readFile((fresh / run / "generations.csv").string()), "b");
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].best, b[i].best);
            EXPECT_EQ(a[i].absentEquivalent, -1);
            EXPECT_EQ(b[i].absentEquivalent >= 0, b[i].stage > 0);
        }
    }
}

TEST(GenerationsCsvVersions, TheReporterContinuesAFileInItsOwnVersion)
{
    ExperimentConfig experiment;
    experiment.stages.resize(1);
    experiment.stages[0].name = "s";
    const std::string path = (scratch("reporter") / "generations.csv").string();
    GenerationStats stats;
    stats.absentEquivalent = 3;
    writeFileAtomic(path, generationsCsvHeader(1) + "\n" + generationsCsvRow(experiment, stats, 1) + "\n");
    RunState state;
    state.completedGenerations = 1;
    CsvReporter reporter(experiment, path);
    reporter.onGenerationStart(state);
    EXPECT_EQ(reporter.version(), 1);
    EXPECT_FALSE(reporter.wantsLayerCensus());
    reporter.onGenerationEnd(state, stats);
    EXPECT_EQ(readFile(path), generationsCsv(experiment, {stats, stats}, 1));
    state.completedGenerations = 0;
    CsvReporter fresh(experiment, path);
    fresh.onGenerationStart(state);
    EXPECT_EQ(fresh.version(), 2);
    EXPECT_TRUE(fresh.wantsLayerCensus());
    fresh.onGenerationEnd(state, stats);
    EXPECT_EQ(readFile(path), generationsCsv(experiment, {stats}, 2));
}

}  // namespace
}  // namespace storage
