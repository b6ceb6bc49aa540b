// tests/replay/replay_test.cpp: the replay app run as a process: reproduction, JSON, lesions, traces, images,
// the learner's latch, and one test per bad input.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <gif_lib.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "evolution/experiment.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "evolution/task.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/csv.h"
#include "storage/experiment_file.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using Result = testing_support::ProcessResult;

/// A fresh folder per test, removed at the end.
class ReplayTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        // The pid too: other checkouts' test runs on this machine use the same temporary folder.
        m_dir =
            fs::path(::testing::TempDir()) / (std::string("replay_") + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override { fs::remove_all(m_dir); }

    std::string path(const std::string& name) const { return (m_dir / name).string(); }

    static std::string quote(const std::string& text) { return "'" + text + "'"; }

    /// Runs `binary args` in the test's folder, capturing stdout, stderr and the exit status.
    Result runBinary(const std::string& binary, const std::string& args) const
    {
        return testing_support::runShell(m_dir, quote(binary) + " " + args);
    }
    Result replay(const std::string& args) const { return runBinary(REPLAY_BINARY, args); }

    static std::string read(const std::string& file) { return testing_support::slurp(file); }
    static void write(const std::string& file, const std::string& text) { testing_support::spit(file, text); }

    /// The single line of a bad-input failure: exit 2, "replay: ..." naming `what`.
    static void expectBadInput(const Result& r, const std::string& what)
    {
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(r.err.rfind("replay: ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(what), std::string::npos) << "message should name " << what << ": " << r.err;
    }

    /// Scores a random L1+L2 genome on PHOTO-obs in a non-default world (so replay must read the experiment's
    /// world) and saves it as evolve would. Returns the path.
    std::string makeControllerFile(const std::string& name) const
    {
        evolution::ExperimentConfig experiment;
        experiment.stages.push_back(evolution::StageConfig{});
        experiment.stages[0].controller = controller::kL1L2Layout;
        experiment.world.arenaWidth = 120.0;
        experiment.world.maxWheelSpeed = 15.0;
        const evolution::ReferenceController random =
            evolution::referenceController("random", 11, controller::kL1L2Layout);

        storage::ControllerFile file;
        file.layout = random.layout;
        file.layoutName = controller::kL1L2Layout;
        file.genome = random.genome;
        file.experiment = storage::toJson(experiment);
        file.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 10);
        const evolution::TrialContext context = evolution::trialContext(experiment, file.task);
        const controller::Controller ctrl = controller::Controller::build(file.layout, file.genome, file.plasticity);
        for (std::uint64_t t = 0; t < 5; ++t) {
            file.trialSeeds.push_back(common::deriveSeed({42, 0, 7, t}));
            file.trials.push_back(evolution::runTrial(ctrl, context, file.trialSeeds.back()));
        }
        file.fitness = evolution::aggregate(file.trials, evolution::Aggregation::Min);
        const std::string p = path(name);
        storage::saveController(p, file);
        return p;
    }

    fs::path m_dir;
};

std::vector<std::string> split(const std::string& line, char sep = ',')
{
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, sep)) cells.push_back(cell);
    if (!line.empty() && line.back() == sep) cells.emplace_back();
    return cells;
}

std::vector<std::string> lines(const std::string& text)
{
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at)
{
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[at + i]);
    return value;
}

// ---- reproduction ------------------------------------------------------------------------------

TEST_F(ReplayTest, SavedControllerReproducesItsFitnessExactly)
{
    const std::string file = makeControllerFile("ctrl.json");
    const Result r = replay(quote(file));
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("reproduced: yes"), std::string::npos) << r.out;
}

TEST_F(ReplayTest, ShippedExampleControllersReproduceExactly)
{
    // The controllers under assets/controllers/ were saved by real evolve runs; a format or simulation change
    // that breaks them must fail here, not in a user's hands.
    int checked = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(ASSETS_DIR) / "controllers")) {
        if (entry.path().extension() != ".json") continue;
        const Result r = replay(quote(entry.path().string()));
        EXPECT_EQ(r.status, 0) << entry.path() << "\n" << r.out << r.err;
        EXPECT_NE(r.out.find("reproduced: yes"), std::string::npos) << entry.path() << "\n" << r.out;
        ++checked;
    }
    EXPECT_GE(checked, 1);
}

TEST_F(ReplayTest, ShippedExampleLayersLoad)
{
    int evolved = 0;
    int references = 0;  // the hand-built reference layers (study/reference_search.h, referenceLayerFiles)
    for (const auto& entry : fs::directory_iterator(fs::path(ASSETS_DIR) / "layers")) {
        if (entry.path().extension() != ".json") continue;
        EXPECT_NO_THROW(storage::loadLayer(entry.path().string())) << entry.path();
        const std::string name = entry.path().filename().string();
        if (name.rfind("layer-", 0) == 0) ++evolved;
        if (name.rfind("reference-", 0) == 0) ++references;
    }
    EXPECT_EQ(evolved, 3);
    EXPECT_EQ(references, 5);
}

TEST_F(ReplayTest, ChangedRecordedFitnessIsNotReproduced)
{
    const std::string file = makeControllerFile("ctrl.json");
    nlohmann::json document = nlohmann::json::parse(read(file));
    const double recorded = document["fitness"].get<double>();
    document["fitness"] = std::nextafter(recorded, 2.0);  // one ulp off
    write(file, document.dump());
    const Result r = replay(quote(file) + " --json");
    EXPECT_EQ(r.status, 1) << r.err;
    const nlohmann::json summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["reproduced"], false);
    EXPECT_EQ(summary["fitness"].get<double>(), recorded);
}

TEST_F(ReplayTest, EvolvedControllerReplaysExactly)
{
#ifdef EVOLVE_BINARY
    // End to end: a tiny evolve run, then replay of the controller file it saved.
    const std::string out = path("run");
    const Result e = runBinary(EVOLVE_BINARY,
                               "--experiment layered --runs 1 --generations 1 --population 4 --set ga.elites=1 "
                               "--threads 1 --quiet --no-plot --out " +
                                   quote(out));
    ASSERT_EQ(e.status, 0) << e.err;
    int replayed = 0;
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
        if (entry.path().extension() != ".json") continue;
        const std::string text = read(entry.path().string());
        if (text.find("\"trialSeeds\"") == std::string::npos || text.find("\"genome\"") == std::string::npos) continue;
        const Result r = replay(quote(entry.path().string()));
        EXPECT_EQ(r.status, 0) << entry.path() << "\n" << r.out << r.err;
        ++replayed;
    }
    EXPECT_GT(replayed, 0) << "no controller file found under " << out;
#else
    GTEST_SKIP() << "the evolve app is not part of this build";
#endif
}

// ---- --json ------------------------------------------------------------------------------------

TEST_F(ReplayTest, JsonSummaryHasTheDocumentedFields)
{
    const std::string file = makeControllerFile("ctrl.json");
    const nlohmann::json recorded = nlohmann::json::parse(read(file));
    const Result r = replay(quote(file) + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["reproduced"], true);
    EXPECT_EQ(summary["fitness"].get<double>(), recorded["fitness"].get<double>());
    EXPECT_EQ(summary["recorded"].get<double>(), recorded["fitness"].get<double>());
    ASSERT_EQ(summary["trials"].size(), 5u);
    for (std::size_t t = 0; t < 5; ++t) {
        const nlohmann::json& trial = summary["trials"][t];
        EXPECT_EQ(trial["seed"].get<std::uint64_t>(), recorded["trialSeeds"][t].get<std::uint64_t>());
        for (const char* key : {"fitness", "meanDistance", "rightTouches", "wrongTouches", "collisions", "target"})
            EXPECT_TRUE(trial.contains(key)) << key;
        EXPECT_EQ(trial["fitness"].get<double>(), recorded["trials"][t]["fitness"].get<double>());
    }
}

TEST_F(ReplayTest, NewTrialsAreNotComparedWithTheRecord)
{
    const std::string file = makeControllerFile("ctrl.json");
    const Result r = replay(quote(file) + " --task learning --trials 3 --seed 5 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json summary = nlohmann::json::parse(r.out);
    EXPECT_TRUE(summary["reproduced"].is_null());
    EXPECT_EQ(summary["task"]["kind"], "learning");
    ASSERT_EQ(summary["trials"].size(), 3u);
    EXPECT_EQ(summary["trials"][1]["seed"].get<std::uint64_t>(), common::deriveSeed({5, 1}));
}

// ---- --lesion ----------------------------------------------------------------------------------

TEST_F(ReplayTest, LesioningAvoidanceChangesTheResultInAnObstacleWorld)
{
    const std::string common = "--reference follower-avoid --task phototaxis --obstacles 10 --trials 10 --json";
    const Result whole = replay(common);
    const Result lesioned = replay(common + " --lesion avoidance");
    ASSERT_EQ(whole.status, 0) << whole.err;
    ASSERT_EQ(lesioned.status, 0) << lesioned.err;
    const nlohmann::json a = nlohmann::json::parse(whole.out);
    const nlohmann::json b = nlohmann::json::parse(lesioned.out);
    EXPECT_EQ(b["lesion"], nlohmann::json::array({"avoidance"}));
    int collisionsA = 0;
    int collisionsB = 0;
    for (std::size_t t = 0; t < 10; ++t) {
        collisionsA += a["trials"][t]["collisions"].get<int>();
        collisionsB += b["trials"][t]["collisions"].get<int>();
    }
    EXPECT_NE(a["mean"].get<double>(), b["mean"].get<double>());
    EXPECT_GT(collisionsB, collisionsA);  // without its reflex the robot runs into things
}

// ---- --world and --set world.* ------------------------------------------------------------------

TEST_F(ReplayTest, WorldAndWorldSettingsChangeTheWorld)
{
    const std::string common = "--reference follower --task phototaxis --trials 5 --json";
    const Result plain = replay(common);
    const Result named = replay(common + " --world calibrated");
    const Result wider = replay(common + " --world calibrated --set world.arenaWidth=120");
    const Result old = replay(common + " --world spec-v2");
    ASSERT_EQ(plain.status, 0) << plain.err;
    ASSERT_EQ(named.status, 0) << named.err;
    ASSERT_EQ(wider.status, 0) << wider.err;
    const nlohmann::json a = nlohmann::json::parse(plain.out);
    EXPECT_EQ(a["worldProfile"], "calibrated");
    EXPECT_EQ(a["trials"], nlohmann::json::parse(named.out)["trials"]);  // the default world is calibrated
    EXPECT_NE(a["mean"], nlohmann::json::parse(wider.out)["mean"]);
    ASSERT_EQ(old.status, 0) << old.err;
    EXPECT_EQ(nlohmann::json::parse(old.out)["worldProfile"], "spec-v2");
    EXPECT_NE(a["mean"], nlohmann::json::parse(old.out)["mean"]);
}

TEST_F(ReplayTest, BadWorldInput)
{
    expectBadInput(replay("--reference follower --world spec-v3"), "--world spec-v3");
    expectBadInput(replay("--reference follower --set world.arena=3"), "--set world.arena: no such key");
    expectBadInput(replay("--reference follower --set ga.trials=3"), "expected world.KEY=VALUE");
}

// ---- --trace -----------------------------------------------------------------------------------

TEST_F(ReplayTest, TraceHasOneRowPerStepAndTheDocumentedHeader)
{
    const std::string csv = path("trace.csv");
    const Result r = replay("--reference learner --task learning --trials 2 --trace-trial 1 --trace " + quote(csv));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<std::string> rows = lines(read(csv));
    ASSERT_EQ(rows.size(), 401u);  // header + 400 LEARN steps
    const std::vector<std::string> expected{"time",
                                            "x",
                                            "y",
                                            "heading",
                                            "left",
                                            "right",
                                            "driving_layer",
                                            "light_a",
                                            "light_b",
                                            "ir_left",
                                            "ir_centre",
                                            "ir_right",
                                            "contact_a",
                                            "contact_b",
                                            "feedback",
                                            "conditional",
                                            "phototaxis_out0",
                                            "phototaxis_out1",
                                            "avoidance_out0",
                                            "avoidance_out1",
                                            "avoidance_out2",
                                            "learning_out0",
                                            "phototaxis_mean_plastic_w",
                                            "avoidance_mean_plastic_w",
                                            "learning_mean_plastic_w",
                                            "right_touches",
                                            "wrong_touches",
                                            "collisions",
                                            "light_a_x",
                                            "light_a_y",
                                            "light_b_x",
                                            "light_b_y"};
    EXPECT_EQ(split(rows[0]), expected);
    const std::vector<std::string> first = split(rows[1]);
    ASSERT_EQ(first.size(), expected.size());
    EXPECT_DOUBLE_EQ(std::stod(first[0]), 0.1);
    EXPECT_EQ(first[22], "");  // the fixed phototaxis layer has no plastic weight
    EXPECT_FALSE(first[24].empty());
    EXPECT_DOUBLE_EQ(std::stod(split(rows[400])[0]), 40.0);
}

// The shortest text that reads back as `value` (what replay prints, std::to_chars).
std::string shortest(double value)
{
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// The number after `label` on its line of replay's summary, as printed.
std::string summaryNumber(const std::string& out, const std::string& label)
{
    for (const std::string& line : lines(out))
        if (line.rfind(label, 0) == 0) {
            std::istringstream in(line.substr(label.size()));
            std::string number;
            in >> number;
            return number;
        }
    return "";
}

TEST_F(ReplayTest, NumbersArePrintedInTheirShortestExactForm)
{
    const std::string file = makeControllerFile("ctrl.json");
    const double recorded = nlohmann::json::parse(read(file))["fitness"].get<double>();
    const Result r = replay(quote(file) + " --trace " + quote(path("trace.csv")));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(summaryNumber(r.out, "fitness"), shortest(recorded)) << r.out;
    EXPECT_EQ(summaryNumber(r.out, "recorded"), shortest(recorded)) << r.out;
    // Every number of the trace reads back to itself and is no longer than it must be (0.1, not 0.10000000000000001).
    const std::vector<std::string> rows = lines(read(path("trace.csv")));
    ASSERT_GT(rows.size(), 2u);
    EXPECT_EQ(split(rows[1])[0], "0.1");
    int numbers = 0;
    for (std::size_t i = 1; i < rows.size(); ++i)
        for (const std::string& cell : split(rows[i])) {
            if (cell.empty() || !(std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-')) continue;
            ASSERT_EQ(shortest(std::stod(cell)), cell) << "row " << i;
            ++numbers;
        }
    EXPECT_GT(numbers, 1000);
}

TEST_F(ReplayTest, ManyTrialsHeadlineTheMeanWithItsStandardErrorAndTheWorstOf5Mean)
{
    const std::string args = "--reference follower --task phototaxis --obstacles 4 --trials 50 --seed 3";
    const Result text = replay(args);
    const Result json = replay(args + " --json");
    ASSERT_EQ(text.status, 0) << text.err;
    ASSERT_EQ(json.status, 0) << json.err;
    const nlohmann::json summary = nlohmann::json::parse(json.out);
    std::vector<double> fitness;
    for (const nlohmann::json& trial : summary["trials"]) fitness.push_back(trial["fitness"].get<double>());
    ASSERT_EQ(fitness.size(), 50u);
    double mean = 0.0, squares = 0.0;
    for (const double f : fitness) mean += f / 50.0;
    for (const double f : fitness) squares += (f - mean) * (f - mean);
    const double standardError = std::sqrt(squares / 49.0 / 50.0);
    EXPECT_NEAR(summary["standardError"].get<double>(), standardError, 1e-12);
    EXPECT_GT(standardError, 0.0);
    // The first number line is the mean with its standard error, then the worst-of-5 mean; the minimum of the 50
    // trials (the file's aggregation) comes after them, labelled as such.
    const std::vector<std::string> out = lines(text.out);
    ASSERT_GE(out.size(), 4u) << text.out;
    EXPECT_EQ(out[1],
              "mean         " + shortest(summary["mean"].get<double>()) + " ± " +
                  shortest(summary["standardError"].get<double>()) + " (standard error)")
        << text.out;
    EXPECT_EQ(out[2].rfind(
                  "worst-of-5   " + shortest(summary["worstOf5Mean"].get<double>()) + " (the mean over 10 groups", 0),
              0u)
        << text.out;
    EXPECT_EQ(out[3].rfind("fitness      " + shortest(*std::min_element(fitness.begin(), fitness.end())) +
                               " (min over the 50 trials",
                           0),
              0u)
        << text.out;
}

TEST_F(ReplayTest, NamesEveryFileItWrote)
{
    const std::string args =
        "--reference learner --task learning --trials 2 --trace-trial 1 --trace t.csv --render r.svg";
    const Result text = replay(args);
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_NE(text.out.find("\ntrace: t.csv (trial 1)\n"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("\nrender: r.svg (trial 1)\n"), std::string::npos) << text.out;
    const Result json = replay(args + " --json");
    ASSERT_EQ(json.status, 0) << json.err;
    EXPECT_EQ(nlohmann::json::parse(json.out)["written"], (nlohmann::json{{"trace", "t.csv"}, {"render", "r.svg"}}));
    EXPECT_TRUE(fs::exists(m_dir / "t.csv"));
    EXPECT_TRUE(fs::exists(m_dir / "r.svg"));
    // Nothing written, nothing named.
    const Result none = replay("--reference learner --task learning --trials 2");
    EXPECT_EQ(none.out.find("trace:"), std::string::npos) << none.out;
    EXPECT_EQ(nlohmann::json::parse(replay("--reference learner --task learning --trials 2 --json").out)["written"],
              nlohmann::json::object());
}

TEST_F(ReplayTest, LearnerLatchesAfterItsFirstWrongTouch)
{
    // Seed 1, trial 35 of LEARN in spec-v2 (the trial was picked there): the learner touches the wrong light
    // several times (measured: 12).
    const std::string csv = path("trace.csv");
    const Result r = replay(
        "--reference learner --task learning --trials 36 --trace-trial 35 --world spec-v2 --trace " + quote(csv));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<std::string> rows = lines(read(csv));
    ASSERT_EQ(rows.size(), 401u);
    const std::vector<std::string> header = split(rows[0]);
    const auto column = [&](const std::string& name) {
        return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    const std::size_t out = column("learning_out0");
    const std::size_t wrong = column("wrong_touches");
    int firstWrong = 0;  // the step whose touch was the first wrong one
    for (std::size_t i = 1; i < rows.size() && firstWrong == 0; ++i)
        if (std::stoi(split(rows[i])[wrong]) > 0) firstWrong = static_cast<int>(i);
    ASSERT_GT(firstWrong, 0) << "no wrong touch in this trial";
    ASSERT_LT(firstWrong, 399);
    // The touch is sensed on the next step: until then the latch reads ~0 (go to A), from then on ~1 (go to B).
    for (int i = 1; i <= firstWrong; ++i)
        EXPECT_LT(std::abs(std::stod(split(rows[static_cast<std::size_t>(i)])[out])), 0.2) << "step " << i;
    for (int i = firstWrong + 1; i <= 400; ++i)
        EXPECT_GE(std::stod(split(rows[static_cast<std::size_t>(i)])[out]), 0.85) << "step " << i;
}

// ---- --render ----------------------------------------------------------------------------------

TEST_F(ReplayTest, PngHasTheRequestedSize)
{
    const std::string png = path("trial.png");
    const Result r = replay("--reference follower --trials 1 --size 321 --render " + quote(png));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string bytes = read(png);
    ASSERT_GT(bytes.size(), 24u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");
    EXPECT_EQ(bigEndian32(bytes, 16), 321u);
    EXPECT_EQ(bigEndian32(bytes, 20), 321u);
}

TEST_F(ReplayTest, SvgHasTheRequestedSize)
{
    const std::string svg = path("trial.svg");
    const Result r = replay("--reference follower-avoid --obstacles 10 --trials 1 --size 400 --render " + quote(svg));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string text = read(svg);
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("width=\"400px\""), std::string::npos);
    EXPECT_NE(text.find("height=\"400px\""), std::string::npos);
}

TEST_F(ReplayTest, GifIsAnimatedAtTheRequestedSize)
{
    const std::string gif = path("trial.gif");
    const Result r = replay("--reference learner --task learning --trials 1 --size 120 --render " + quote(gif));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string bytes = read(gif);
    ASSERT_GT(bytes.size(), 10u);
    EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
    EXPECT_EQ(static_cast<unsigned char>(bytes[6]) | (static_cast<unsigned char>(bytes[7]) << 8), 120);
    EXPECT_EQ(static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8), 120);
    int error = 0;
    GifFileType* file = DGifOpenFileName(gif.c_str(), &error);
    ASSERT_NE(file, nullptr) << GifErrorString(error);
    ASSERT_EQ(DGifSlurp(file), GIF_OK) << GifErrorString(file->Error);
    EXPECT_EQ(file->ImageCount, 201);  // a frame every 2nd of 400 steps, plus the start
    DGifCloseFile(file, &error);
}

TEST_F(ReplayTest, GifFramesAreTheChangedRectangleOnly)
{
    // After the first (whole) frame, each frame covers only what changed: the robot's neighbourhood, the trail
    // and the step counter, with unchanged pixels transparent.
    const std::string gif = path("trial.gif");
    const Result r =
        replay(quote(std::string(ASSETS_DIR) + "/controllers/layered-seed1-run0.json") + " --render " + quote(gif));
    ASSERT_EQ(r.status, 0) << r.err;
    int error = 0;
    GifFileType* file = DGifOpenFileName(gif.c_str(), &error);
    ASSERT_NE(file, nullptr) << GifErrorString(error);
    ASSERT_EQ(DGifSlurp(file), GIF_OK) << GifErrorString(file->Error);
    ASSERT_EQ(file->ImageCount, 201);
    EXPECT_EQ(file->SavedImages[0].ImageDesc.Width, 600);
    EXPECT_EQ(file->SavedImages[0].ImageDesc.Height, 600);
    long pixels = 0;
    for (int i = 1; i < file->ImageCount; ++i) {
        const GifImageDesc& d = file->SavedImages[i].ImageDesc;
        EXPECT_LE(d.Left + d.Width, 600);
        EXPECT_LE(d.Top + d.Height, 600);
        pixels += static_cast<long>(d.Width) * d.Height;
        GraphicsControlBlock control{};
        ASSERT_EQ(DGifSavedExtensionToGCB(file, i, &control), GIF_OK);
        EXPECT_EQ(control.TransparentColor, 255);
    }
    EXPECT_LT(pixels, 200L * 600 * 600 / 2);  // well under half of 200 whole frames
    DGifCloseFile(file, &error);
    // 2.5 MB when every frame was the whole picture; about 0.11 MB now.
    EXPECT_LT(read(gif).size(), 300000u);
}

// ---- bad input: exit 2, one line naming the culprit, no partial file ---------------------------

TEST_F(ReplayTest, MissingFile) { expectBadInput(replay(quote(path("nope.json"))), "nope.json"); }

TEST_F(ReplayTest, MalformedJson)
{
    const std::string file = path("broken.json");
    write(file, "{\"format\": ");
    expectBadInput(replay(quote(file)), "broken.json");
}

TEST_F(ReplayTest, UnknownKey)
{
    const std::string file = makeControllerFile("ctrl.json");
    nlohmann::json document = nlohmann::json::parse(read(file));
    document["fitnes"] = 1.0;
    write(file, document.dump());
    expectBadInput(replay(quote(file)), "fitnes");
}

TEST_F(ReplayTest, WrongGeneCount)
{
    const std::string file = makeControllerFile("ctrl.json");
    nlohmann::json document = nlohmann::json::parse(read(file));
    nlohmann::json& layers = document["genome"]["layers"];
    ASSERT_TRUE(layers.is_array());
    nlohmann::json& synapses = layers[0]["synapses"];
    ASSERT_TRUE(synapses.is_array());
    synapses.erase(synapses.begin());
    write(file, document.dump());
    const Result r = replay(quote(file));
    expectBadInput(r, "ctrl.json");
    EXPECT_NE(r.err.find("expected 18 synapses, got 17"), std::string::npos) << r.err;
}

TEST_F(ReplayTest, AFileOfAnotherKindIsNamedAsSuch)
{
    write(path("layer.json"),
          R"({"format": "layered-evolution-layer", "version": 1, "name": "avoidance", "shape": {}})");
    expectBadInput(replay(quote(path("layer.json"))), "layer.json: this is a layer file; expected a controller file");
    write(path("experiment.json"), R"({"name": "x", "stages": []})");
    expectBadInput(replay(quote(path("experiment.json"))),
                   "experiment.json: this is an experiment file; expected a controller file");
}

TEST_F(ReplayTest, UnknownLesionLayer)
{
    const Result r = replay("--reference follower --lesion wings");
    expectBadInput(r, "--lesion wings");
    EXPECT_NE(r.err.find("phototaxis"), std::string::npos) << r.err;  // lists the layers there are
}

TEST_F(ReplayTest, UnknownReference) { expectBadInput(replay("--reference genius"), "genius"); }

TEST_F(ReplayTest, UnsupportedRenderExtension)
{
    const std::string bmp = path("trial.bmp");
    expectBadInput(replay("--reference follower --render " + quote(bmp)), "--render");
    EXPECT_FALSE(fs::exists(bmp));
}

TEST_F(ReplayTest, UnwritableOutput)
{
    const std::string csv = path("missing-folder/trace.csv");
    expectBadInput(replay("--reference follower --trace " + quote(csv)), "missing-folder/trace.csv");
    const std::string png = path("missing-folder/trial.png");
    expectBadInput(replay("--reference follower --render " + quote(png)), "missing-folder/trial.png");
    EXPECT_FALSE(fs::exists(path("missing-folder")));
}

// An existing file that is not a regular one is written through, never replaced: before, a symbolic link, a FIFO
// or a device (as root: /dev/full itself) became a regular file.
TEST_F(ReplayTest, TraceAndRenderKeepASymbolicLinkAndWriteItsTarget)
{
    fs::create_directories(path("kept"));
    fs::create_symlink("kept/trace.csv", path("trace.csv"));
    fs::create_symlink("kept/trial.svg", path("trial.svg"));
    const Result r = replay("--reference follower --trials 1 --trace trace.csv --render trial.svg");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("trace.csv")));
    EXPECT_TRUE(fs::is_symlink(path("trial.svg")));
    EXPECT_EQ(read(path("kept/trace.csv")).rfind("time,x,y,heading,", 0), 0u);
    EXPECT_NE(read(path("kept/trial.svg")).find("<svg"), std::string::npos);
}

TEST_F(ReplayTest, TraceIntoAFifoIsWrittenThroughIt)
{
    ASSERT_EQ(::mkfifo(path("trace.fifo").c_str(), 0600), 0);
    const Result r =
        runBinary("/bin/sh",
                  "-c " +
                      quote("timeout 10 cat trace.fifo > got.csv & " + quote(REPLAY_BINARY) +
                            " --reference follower --trials 1 --trace trace.fifo; status=$?; wait; exit $status"));
    ASSERT_EQ(r.status, 0) << r.err;
    struct stat info {};
    ASSERT_EQ(::lstat(path("trace.fifo").c_str(), &info), 0);
    EXPECT_TRUE(S_ISFIFO(info.st_mode));
    EXPECT_EQ(read(path("got.csv")).rfind("time,x,y,heading,", 0), 0u);
}

TEST_F(ReplayTest, RenderIntoADeviceWritesThroughItAndReportsItsError)
{
    // Copies of /dev/null and /dev/full in the test's folder (making device nodes needs root).
    if (::mknod(path("null.png").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        ::mknod(path("full.csv").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
        GTEST_SKIP() << "cannot make device nodes here (not root)";
    const Result r = replay("--reference follower --trials 1 --render null.png");
    EXPECT_EQ(r.status, 0) << r.err;
    expectBadInput(replay("--reference follower --trials 1 --trace full.csv"),
                   "--trace: cannot write full.csv: No space left on device");
    for (const char* device : {"null.png", "full.csv"}) {
        struct stat info {};
        ASSERT_EQ(::lstat(path(device).c_str(), &info), 0);
        EXPECT_TRUE(S_ISCHR(info.st_mode)) << device;
    }
}

TEST_F(ReplayTest, LayerNamesInTheTraceAreQuotedByTheCsvRules)
{
    // A controller file's layer names reach the trace's header and driving_layer column as they are; before, a
    // comma in one split its columns.
    const nlohmann::json file = nlohmann::json::parse(read(makeControllerFile("c.json")));
    const std::string old = file["layout"]["layers"][1]["name"];
    ASSERT_EQ(old, "avoidance");
    std::string text = file.dump();
    for (std::size_t at = text.find("\"avoidance\""); at != std::string::npos; at = text.find("\"avoidance\"", at + 1))
        text.replace(at, 11, "\"avoid,ance\"");
    write(path("renamed.json"), text);
    const Result r = replay(quote(path("renamed.json")) + " --trials 1 --trace t.csv");
    ASSERT_LE(r.status, 1) << r.err;  // 1: a new name, so not the recorded fitness
    const std::vector<storage::CsvRecord> records = storage::readCsvRecords(read(path("t.csv")), "t.csv");
    ASSERT_GT(records.size(), 2u);
    const std::vector<std::string>& header = records[0].fields;
    EXPECT_NE(std::find(header.begin(), header.end(), "avoid,ance_out0"), header.end());
    EXPECT_NE(std::find(header.begin(), header.end(), "avoid,ance_mean_plastic_w"), header.end());
    for (const storage::CsvRecord& record : records)
        EXPECT_EQ(record.fields.size(), header.size()) << "line " << record.line;
}

TEST_F(ReplayTest, BadFlags)
{
    expectBadInput(replay("--reference follower --trials 0"), "--trials");
    expectBadInput(replay("--reference follower --task swim"), "--task");
    expectBadInput(replay("--reference follower --frobnicate"), "frobnicate");
    expectBadInput(replay(""), "FILE.json");
    expectBadInput(replay("--reference follower --trials 2 --trace-trial 2 --trace x.csv"), "--trace-trial");
}

TEST_F(ReplayTest, TraceTrialWithoutTraceOrRenderIsRefused)
{
    const Result r = replay("--reference follower --trials 2 --trace-trial 1");
    expectBadInput(r, "--trace-trial 1");
    EXPECT_NE(r.err.find("--trace FILE.csv or --render FILE"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << "nothing ran: " << r.out;
    const Result traced = replay("--reference follower --trials 2 --trace-trial 1 --trace " + quote(path("t.csv")));
    EXPECT_EQ(traced.status, 0) << traced.err;
}

}  // namespace
