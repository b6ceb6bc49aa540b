// tests/study/fitness_plot_test.cpp: the fitness figure's data and script from a tiny job's folder
// (study/fitness_plot.h), with gnuplot hidden from PATH and, where installed, with it.
#include "study/fitness_plot.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/job.h"
#include "storage/output_folder.h"
#include "support/tiny_layered.h"

namespace study {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

fs::path scratch(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-fitness-plot-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Every generation's statistics as the job's reporters saw them (runJob calls `progress` on its one thread here).
class Rows : public Reporter {
public:
    void onGenerationEnd(const RunState&, const GenerationStats& stats) override { all.push_back(stats); }
    std::vector<GenerationStats> all;
};

// A finished two-run job of the layered schedule; returns its generations' statistics, both runs.
std::vector<GenerationStats> tinyJob(const fs::path& dir)
{
    const ExperimentConfig experiment = testing_support::tinyLayered("tiny-plot",
                                                                     {.seed = 5,
                                                                      .runs = 2,
                                                                      .population = 6,
                                                                      .trials = 2,
                                                                      .generations = 3,
                                                                      .steps = 30,
                                                                      .learningSteps = 40,
                                                                      .retestTrials = 5});
    std::vector<RunState> states = storage::loadOrStartRuns(experiment, {}, dir.string());
    Rows rows;
    storage::JobOptions options;
    options.progress = &rows;
    EXPECT_TRUE(storage::runJob(experiment, dir.string(), states, options));
    return rows.all;
}

// The .dat a stage should get, from the runs' histories: per generation, the run count and the mean, min,
// max, q1 and q3 (interpolated) of best and mean over the two runs, computed here by hand.
std::string expectedDat(const std::vector<GenerationStats>& history, int stage)
{
    std::map<int, std::vector<const GenerationStats*>> byGeneration;
    for (const GenerationStats& stats : history)
        if (stats.stage == stage) byGeneration[stats.generation].push_back(&stats);
    std::string text =
        "# generation runs best_mean best_min best_max mean_mean mean_min mean_max best_q1 best_q3 mean_q1 mean_q3\n";
    for (const auto& [generation, rows] : byGeneration) {
        EXPECT_EQ(rows.size(), 2u);
        const auto spread = [&](double GenerationStats::*field) {
            // The plot averages the file's values, which are the history's rounded to "%.12g".
            const double a = std::stod(storage::formatNumber(rows[0]->*field)),
                         b = std::stod(storage::formatNumber(rows[1]->*field));
            const double lo = std::min(a, b), hi = std::max(a, b);
            struct {
                double mean, min, max, q1, q3;
            } s{(lo + hi) / 2, lo, hi, lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)};
            return s;
        };
        const auto best = spread(&GenerationStats::best), mean = spread(&GenerationStats::mean);
        text += std::to_string(generation) + " 2";
        for (double v :
             {best.mean, best.min, best.max, mean.mean, mean.min, mean.max, best.q1, best.q3, mean.q1, mean.q3})
            text += " " + storage::formatNumber(v);
        text += "\n";
    }
    return text;
}

// Sets PATH for the test's scope and restores it.
class ScopedPath {
public:
    explicit ScopedPath(const std::string& value) : m_old(std::getenv("PATH") ? std::getenv("PATH") : "")
    {
        setenv("PATH", value.c_str(), 1);
    }
    ~ScopedPath() { setenv("PATH", m_old.c_str(), 1); }

private:
    std::string m_old;
};

TEST(PlotFitness, WithoutGnuplotTheDataAndScriptAreStillWritten)
{
    const fs::path dir = scratch("no-gnuplot");
    const std::vector<GenerationStats> rows = tinyJob(dir);
    PlotResult result;
    {
        const ScopedPath path("/nonexistent-le-test");
        result = plotFitness(dir.string());
    }
    EXPECT_FALSE(result.plotted);
    EXPECT_EQ(result.message,
              "gnuplot not found on PATH: figures skipped (the .dat and .gp files are in " +
                  (dir / "figures").string() + ")");
    const fs::path figures = dir / "figures";
    EXPECT_EQ(result.files,
              (std::vector<std::string>{
                  (figures / "fitness-stage-0.dat").string(), (figures / "fitness-stage-1.dat").string(),
                  (figures / "fitness-stage-2.dat").string(), (figures / "fitness.gp").string()}));
    for (int stage = 0; stage < 3; ++stage)
        EXPECT_EQ(storage::readFile((figures / ("fitness-stage-" + std::to_string(stage) + ".dat")).string()),
                  expectedDat(rows, stage))
            << "stage " << stage;
    const std::string script = storage::readFile((figures / "fitness.gp").string());
    EXPECT_NE(script.find("set multiplot layout 1,3 title 'no-gnuplot'\n"), std::string::npos) << script;
    for (const char* title : {"stage 0: phototaxis", "stage 1: avoidance", "stage 2: learning"})
        EXPECT_NE(script.find(title), std::string::npos) << title;
    EXPECT_NE(script.find("min-max over 2 runs"), std::string::npos);
    EXPECT_FALSE(fs::exists(figures / "fitness.png"));
}

TEST(PlotFitness, WithGnuplotTheFiguresAreWrittenAndTheDataIsTheSame)
{
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
    const fs::path dir = scratch("gnuplot");
    const std::vector<GenerationStats> rows = tinyJob(dir);
    const PlotResult result = plotFitness(dir.string());
    const fs::path figures = dir / "figures";
    ASSERT_TRUE(result.plotted) << result.message;
    EXPECT_EQ(result.message,
              "figures: " + (figures / "fitness.png").string() + " and " + (figures / "fitness.svg").string());
    EXPECT_EQ(result.files.size(), 6u);
    EXPECT_GT(fs::file_size(figures / "fitness.png"), 0u);
    EXPECT_NE(storage::readFile((figures / "fitness.svg").string()).find("<svg"), std::string::npos);
    EXPECT_FALSE(fs::exists(figures / "fitness.png.tmp"));
    EXPECT_EQ(storage::readFile((figures / "fitness-stage-2.dat").string()), expectedDat(rows, 2));
}

TEST(PlotFitness, NamesReachGnuplotAsSingleQuotedTextOfSafeCharactersOnly)
{
    EXPECT_EQ(gnuplotText("stage 0: phototaxis (L1), 2 runs"), "'stage 0: phototaxis (L1), 2 runs'");
    EXPECT_EQ(gnuplotText("a_b^c{d}|e~f [g] #1 50% x=y+z*w!? /h"), "'a_b^c{d}|e~f [g] #1 50% x=y+z*w!? /h'");
    // Everything that could end the string, run a command, expand a macro or escape is replaced.
    EXPECT_EQ(gnuplotText("`touch x`"), "'?touch x?'");
    EXPECT_EQ(gnuplotText("$(touch x);'\"\\@m"), "'?(touch x)?\?\?\?\?m'");
    EXPECT_EQ(gnuplotText("a\nb\rc\td\x01"
                          "e"),
              "'a?b?c?d?e'");
    EXPECT_EQ(gnuplotText("<b>&amp;"), "'?b?\?amp?'");
    // Well-formed UTF-8 letters stay; a malformed or overlong sequence and C1 controls do not.
    EXPECT_EQ(gnuplotText("Phototaxis \xc3\xbc \xe2\x80\x93 \xf0\x9f\x90\xa2"),
              "'Phototaxis \xc3\xbc \xe2\x80\x93 \xf0\x9f\x90\xa2'");
    EXPECT_EQ(gnuplotText("\xc3"), "'?'");
    EXPECT_EQ(gnuplotText("\xc0\xa7"), "'?\?'");        // an overlong '\''
    EXPECT_EQ(gnuplotText("\xc2\x85"), "'?\?'");        // U+0085, a C1 newline
    EXPECT_EQ(gnuplotText("\xed\xa0\x80"), "'?\?\?'");  // a surrogate
    EXPECT_EQ(gnuplotText(""), "''");
}

TEST(PlotFitness, TheScriptHoldsNoNameFromDataOutsideSafeSingleQuotes)
{
    const fs::path dir = scratch("hostile-names");
    tinyJob(dir);
    // A received folder's generations.csv with a stage name that would run a command in a double-quoted string.
    for (const char* run : {"run-000", "run-001"}) {
        const fs::path csv = dir / run / "generations.csv";
        std::string text = storage::readFile(csv.string());
        for (std::size_t at = text.find(",phototaxis,"); at != std::string::npos; at = text.find(",phototaxis,", at))
            text.replace(at, 12, ",\"p`touch MARK`$(touch MARK2)\"\"\\\",");
        storage::writeFileAtomic(csv.string(), text);
    }
    {
        const ScopedPath path("/nonexistent-le-test");
        plotFitness(dir.string());
    }
    const std::string script = storage::readFile((dir / "figures" / "fitness.gp").string());
    EXPECT_NE(script.find("set title 'stage 0: p?touch MARK?\?(touch MARK2)?\?'\n"), std::string::npos) << script;
    const std::string body = script.substr(script.find('\n') + 1);  // the first line is a comment with back-quotes
    EXPECT_EQ(body.find('`'), std::string::npos) << body;
    EXPECT_EQ(body.find('"'), std::string::npos) << body;
    EXPECT_EQ(body.find('$'), std::string::npos) << body;
    std::size_t backslashes = 0, continuations = 0;
    for (std::size_t i = 0; i < body.size(); ++i)
        if (body[i] == '\\') {
            ++backslashes;
            continuations += i + 1 < body.size() && body[i + 1] == '\n' ? 1 : 0;
        }
    EXPECT_EQ(backslashes, continuations) << body;  // only line continuations
}

TEST(PlotFitness, AFolderWithoutRunsOrWithABadCsvIsAnError)
{
    const fs::path empty = scratch("empty");
    EXPECT_THROW(plotFitness(empty.string()), common::Error);
    EXPECT_THROW(plotFitness((empty / "missing").string()), common::Error);
    const fs::path bad = scratch("bad");
    fs::create_directories(bad / "run-000");
    storage::writeFileAtomic((bad / "run-000" / "generations.csv").string(),
                             "run,stage,stage_name,generation,best,mean,worst,mean_connections\n0,0,p,0,x,1,1,\n");
    try {
        plotFitness(bad.string());
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  (bad / "run-000" / "generations.csv").string() + ":2 best: expected a number, got 'x'");
    }
}

}  // namespace
}  // namespace study
