// tests/apps/figure_phase_test.cpp: the figure phase of evolve and plot as processes: names from data never run as
// gnuplot code; gnuplot dies with a killed evolve and a resume at once ends like an uninterrupted job; SIGINT and
// SIGTERM while gnuplot runs are an interrupt; a signalled gnuplot is reported as such; the two figures are
// installed together or not at all. A fake `gnuplot` first on PATH (a shell script) plays the slow or failing one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/job_folder.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::gone;
using testing_support::lines;
using testing_support::processGroup;
using testing_support::slurp;
using testing_support::spit;
using testing_support::temporariesIn;

fs::path scratch(const std::string& name)
{
    return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "figure-phase", name);
}

// A small two-stage job (2 runs of 3 generations a stage, 6 genomes x 2 trials of 40 steps): seconds.
nlohmann::json experiment()
{
    return nlohmann::json::parse(R"({
  "name": "figure-test", "id": "F", "seed": 11, "runs": 2,
  "ga": {"population": 6, "elites": 2, "trials": 2},
  "stages": [
    {"name": "phototaxis", "controller": "L1", "task": {"kind": "phototaxis", "obstacles": 0, "steps": 40},
     "generations": 3, "retests": [{"name": "photo", "task": {"kind": "phototaxis", "obstacles": 0, "steps": 40}, "trials": 5}]},
    {"name": "avoidance", "controller": "L1+L2", "task": {"kind": "phototaxis", "obstacles": 4, "steps": 40},
     "generations": 3, "inherit": "best", "frozen": ["phototaxis"],
     "retests": [{"name": "photo-obstacles", "task": {"kind": "phototaxis", "obstacles": 4, "steps": 40}, "trials": 5}]}
  ]
})");
}

bool haveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string realGnuplot(const fs::path& cwd)
{
    const testing_support::ProcessResult which = testing_support::runShell(cwd, "command -v gnuplot");
    return which.out.substr(0, which.out.find('\n'));
}

// `dir`/bin/gnuplot with `body` (a shell script after the #! line); returns the bin folder, for PATH.
fs::path fakeGnuplot(const fs::path& dir, const std::string& body)
{
    fs::create_directories(dir / "bin");
    spit(dir / "bin" / "gnuplot", "#!/bin/sh\n" + body);
    fs::permissions(dir / "bin" / "gnuplot", fs::perms::owner_all);
    return dir / "bin";
}

struct Ended {
    int status = -1;  // exit status; -1 if killed
    int signal = 0;   // the signal that ended it
    std::string err;
};

// A process started with `args` in `cwd`; `pathFirst` (if any) is put first on its PATH; `ownGroup`: its own
// process group, so a signal to the group reaches it and its children as a Ctrl-C does.
struct Started {
    pid_t pid = -1;
    fs::path errPath;
};

Started start(const fs::path& cwd, const std::string& program, const std::vector<std::string>& args,
              const fs::path& pathFirst = {}, bool ownGroup = false)
{
    Started started;
    started.errPath = cwd / ".stderr";
    const std::string path = pathFirst.empty() ? "" : pathFirst.string() + ":" + std::getenv("PATH");
    started.pid = testing_support::startProcess(cwd, program, args, started.errPath, [path, ownGroup] {
        if (!path.empty()) setenv("PATH", path.c_str(), 1);
        if (ownGroup) setpgid(0, 0);
    });
    return started;
}

Ended wait(const Started& started)
{
    int status = 0;
    waitpid(started.pid, &status, 0);
    Ended ended;
    ended.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    ended.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    ended.err = slurp(started.errPath);
    return ended;
}

Ended runProgram(const fs::path& cwd, const std::string& program, const std::vector<std::string>& args,
                 const fs::path& pathFirst = {})
{
    return wait(start(cwd, program, args, pathFirst));
}

// Waits (up to 60 s) until `ready()` holds.
bool waitFor(const std::function<bool()>& ready)
{
    for (int i = 0; i < 6000; ++i) {
        if (ready()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

// The pid a fake gnuplot wrote into `file` (0 until it has).
pid_t pidIn(const fs::path& file)
{
    pid_t pid = 0;
    std::istringstream(slurp(file)) >> pid;
    return pid;
}

// Every file under `root` whose name starts with "MARK" (what an injected `touch MARK...` would make).
std::vector<std::string> markers(const fs::path& root)
{
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(root))
        if (e.path().filename().string().rfind("MARK", 0) == 0) found.push_back(e.path().string());
    return found;
}

// A name that runs `touch MARK<tag>-...` through every quoting gnuplot or a shell could give it.
std::string hostile(const std::string& tag)
{
    const std::string m = "MARK" + tag;
    return "x`touch " + m + "-bq`$(touch " + m + "-sub)\"; system(\"touch " + m + "-dq\"); \"'; system('touch " + m +
        "-sq'); '\\\n`touch " + m + "-nl`@" + m;
}

// The same for a stage name, which evolve holds to no commas, double quotes or control characters (a CSV field).
std::string hostileStage(const std::string& tag)
{
    const std::string m = "MARK" + tag;
    return "x`touch " + m + "-bq`$(touch " + m + "-sub)'; system('touch " + m + "-sq'); '\\`touch " + m + "-bs`@" + m;
}

TEST(FigureSafety, NamesFromDataNeverRunAsGnuplotCodeAndTheFiguresAreStillDrawn)
{
    if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
    const fs::path dir = scratch("injection");
    // An experiment file whose id, paperSection and first stage's name run commands
    // (its name names the output folder, so it is held to letters, digits and '.-_'); the second stage's name
    // through --set, as on a command line.
    nlohmann::json config = experiment();
    config["id"] = hostile("id");
    config["paperSection"] = hostile("section");
    config["stages"][0]["name"] = hostileStage("stage");
    spit(dir / "experiment.json", config.dump(1));
    const std::string setName = "stages.1.name=" + nlohmann::json(hostileStage("set")).dump();
    const Ended evolve = runProgram(
        dir, EVOLVE_BIN, {"--config", "experiment.json", "--set", setName, "--out", "job", "--quiet", "--no-report"});
    ASSERT_EQ(evolve.status, 0) << evolve.err;
    EXPECT_EQ(markers(dir), std::vector<std::string>{});
    const fs::path figures = dir / "job" / "figures";
    EXPECT_GT(fs::file_size(figures / "fitness.png"), 1000u);
    const std::string script = slurp(figures / "fitness.gp");
    EXPECT_NE(script.find("set title 'stage 0: x?touch MARKstage-bq?\?(touch MARKstage-sub)?\? system(?touch "
                          "MARKstage-sq?)? ?\?\?touch MARKstage-bs?\?MARKstage'"),
              std::string::npos)
        << script;

    // A received folder's generations.csv with the stage names edited: plot, and a resume, which draws again.
    const auto csvField = [](const std::string& text) {
        std::string quoted;
        for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return "\"" + quoted + "\"";
    };
    for (const char* run : {"run-000", "run-001"}) {
        const fs::path csv = dir / "job" / run / "generations.csv";
        std::string text = slurp(csv);
        const std::string from = "," + hostileStage("stage") + ",", to = "," + csvField(hostile("csv")) + ",";
        int replaced = 0;
        for (std::size_t at = text.find(from); at != std::string::npos;
             at = text.find(from, at + to.size()), ++replaced)
            text.replace(at, from.size(), to);
        EXPECT_EQ(replaced, 3) << run;  // stage 0's generations
        spit(csv, text);
    }
    const Ended plot = runProgram(dir, PLOT_BIN, {"job"});
    ASSERT_EQ(plot.status, 0) << plot.err;
    EXPECT_NE(slurp(figures / "fitness.gp").find("stage 0: x?touch MARKcsv-bq?"), std::string::npos);
    const Ended resume = runProgram(dir, EVOLVE_BIN, {"--resume", "job", "--quiet", "--no-report"});
    EXPECT_EQ(resume.status, 0) << resume.err;
    EXPECT_EQ(markers(dir), std::vector<std::string>{});

    // A folder without a manifest is titled by its name: one that runs commands.
    const fs::path named = dir / ("dl`touch MARKfolder-bq`$(touch MARKfolder-sub)\"'\\\n" + std::string("x"));
    fs::create_directories(named / "run-000");
    fs::copy_file(dir / "job" / "run-000" / "generations.csv", named / "run-000" / "generations.csv");
    const Ended folder = runProgram(dir, PLOT_BIN, {named.filename().string()});
    ASSERT_EQ(folder.status, 0) << folder.err;
    EXPECT_GT(fs::file_size(named / "figures" / "fitness.png"), 1000u);
    EXPECT_NE(
        slurp(named / "figures" / "fitness.gp").find("title 'dl?touch MARKfolder-bq?\?(touch MARKfolder-sub)?\?\?\?x'"),
        std::string::npos);
    // A failure names the folder as a shell would read it back: pasting the suggested command runs nothing.
    const Ended failed = runProgram(dir, PLOT_BIN, {named.filename().string()}, fakeGnuplot(dir, "exit 1\n"));
    EXPECT_EQ(failed.status, 2);
    EXPECT_NE(
        failed.err.find("(draw them again with `plot 'dl`touch MARKfolder-bq`$(touch MARKfolder-sub)\"'\\''\\\nx'`)"),
        std::string::npos)
        << failed.err;
    EXPECT_EQ(markers(dir), std::vector<std::string>{});
}

// The arguments of a job with figures and a report, the same relative paths in every folder.
const std::vector<std::string> kStart{"--config", "experiment.json", "--out",  "job", "--threads",
                                      "2",        "--quiet",         "--force"};
const std::vector<std::string> kResume{"--resume", "job", "--threads", "2", "--quiet"};

fs::path prepare(const std::string& name)
{
    const fs::path dir = scratch(name);
    spit(dir / "experiment.json", experiment().dump(1));
    return dir;
}

// A fake gnuplot that records its pid in `pidFile` and then, like a slow gnuplot, keeps writing the PNG temporary
// it was told to draw (`-e "pngfile='fitness.png.tmp.<pid>'; ..."`) until it is killed.
std::string slowGnuplot(const fs::path& pidFile)
{
    return "echo $$ > '" + pidFile.string() + ".tmp'; mv '" + pidFile.string() + ".tmp' '" + pidFile.string() + "'\n" +
        "png=${2#pngfile=\\'}; png=${png%%\\'*}\n"
        "while :; do echo partial > \"$png\"; sleep 0.02; done\n";
}

// Whether `folder` holds a PNG temporary (fitness.png.tmp.*).
bool holdsPngTemporary(const fs::path& folder)
{
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
        if (e.path().filename().string().rfind("fitness.png.tmp.", 0) == 0) return true;
    return false;
}

TEST(FigurePhase, GnuplotDiesWithAKilledEvolveAndAResumeAtOnceEndsLikeAnUninterruptedJob)
{
    // Before, the orphaned gnuplot kept writing figures/fitness.*.tmp.<pid> into the folder the resume held.
    if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
    const fs::path refDir = prepare("kill-reference");
    const Ended reference = runProgram(refDir, EVOLVE_BIN, kStart);
    ASSERT_EQ(reference.status, 0) << reference.err;

    const fs::path dir = prepare("killed-in-gnuplot");
    const fs::path pidFile = dir / "gnuplot.pid";
    const Started evolve = start(dir, EVOLVE_BIN, kStart, fakeGnuplot(dir, slowGnuplot(pidFile)));
    ASSERT_TRUE(waitFor([&] { return pidIn(pidFile) > 0 && holdsPngTemporary(dir / "job" / "figures"); }))
        << slurp(evolve.errPath);
    const pid_t gnuplot = pidIn(pidFile);
    EXPECT_EQ(processGroup(gnuplot), gnuplot);  // its own group: a Ctrl-C reaches evolve, which decides
    kill(evolve.pid, SIGKILL);
    EXPECT_EQ(wait(evolve).signal, SIGKILL);
    const Ended resumed = runProgram(dir, EVOLVE_BIN, kResume);  // at once, with the real gnuplot
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_TRUE(gone(gnuplot, 2.0)) << "gnuplot outlived its killed evolve";
    if (!gone(gnuplot, 0.0)) kill(gnuplot, SIGKILL);              // not to outlive a failed test
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // what an orphan would write now, it has
    testing_support::expectSameFiles(refDir / "job", dir / "job");
}

TEST(FigurePhase, SigintOrSigtermWhileGnuplotRunsIsAnInterruptWithTheResumeLine)
{
    // Before, Ctrl-C reached gnuplot too and evolve exited 2 with "gnuplot failed (exit status -1)".
    if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
    for (const int signal : {SIGINT, SIGTERM}) {
        const fs::path dir = prepare("interrupted-" + std::to_string(signal));
        const fs::path pidFile = dir / "gnuplot.pid";
        const Started evolve = start(dir, EVOLVE_BIN, kStart, fakeGnuplot(dir, slowGnuplot(pidFile)), true);
        ASSERT_TRUE(waitFor([&] { return pidIn(pidFile) > 0; })) << slurp(evolve.errPath);
        const pid_t gnuplot = pidIn(pidFile);
        kill(-evolve.pid, signal);  // to the whole process group, as a Ctrl-C or a job control kill
        const Ended ended = wait(evolve);
        EXPECT_EQ(ended.status, 128 + signal) << ended.err;
        EXPECT_NE(ended.err.find("evolve: interrupted: continue with `evolve --resume job`\n"), std::string::npos)
            << ended.err;
        EXPECT_EQ(ended.err.find("gnuplot"), std::string::npos) << ended.err;
        EXPECT_TRUE(gone(gnuplot, 2.0));
        if (!gone(gnuplot, 0.0)) kill(gnuplot, SIGKILL);  // not to outlive a failed test
        EXPECT_EQ(temporariesIn(dir / "job" / "figures"), std::vector<std::string>{});
        EXPECT_FALSE(fs::exists(dir / "job" / "figures" / "fitness.png"));
        EXPECT_FALSE(fs::exists(dir / "job" / "report.html"));
        EXPECT_TRUE(fs::exists(dir / "job" / "summary.json"));  // the runs are complete
        const Ended resumed = runProgram(dir, EVOLVE_BIN, kResume);
        ASSERT_EQ(resumed.status, 0) << resumed.err;
        EXPECT_GT(fs::file_size(dir / "job" / "figures" / "fitness.png"), 1000u);
        EXPECT_TRUE(fs::exists(dir / "job" / "report.html"));
    }
}

// A finished job whose figures are distinctive stand-ins ("old png", "old svg"), to see whether a plot replaced them.
fs::path jobWithOldFigures(const std::string& name)
{
    const fs::path dir = prepare(name);
    std::vector<std::string> args = kStart;
    args.push_back("--no-plot");
    args.push_back("--no-report");
    const Ended evolve = runProgram(dir, EVOLVE_BIN, args);
    EXPECT_EQ(evolve.status, 0) << evolve.err;
    fs::create_directories(dir / "job" / "figures");
    spit(dir / "job" / "figures" / "fitness.png", "old png");
    spit(dir / "job" / "figures" / "fitness.svg", "old svg");
    return dir;
}

TEST(FigurePhase, AGnuplotKilledByASignalIsReportedAsSuchAndItsExitStatusAsSuch)
{
    const fs::path dir = jobWithOldFigures("signalled");
    const Ended killed = runProgram(dir, PLOT_BIN, {"job"}, fakeGnuplot(dir, "echo drawing\nkill -KILL $$\n"));
    EXPECT_EQ(killed.status, 2);
    EXPECT_EQ(killed.err,
              "plot: figures: gnuplot was killed by signal 9 (Killed): drawing; no figure was installed "
              "(draw them again with `plot job`)\n");
    const Ended exited = runProgram(dir, PLOT_BIN, {"job"}, fakeGnuplot(dir, "echo 'line 1: bad'\nexit 3\n"));
    EXPECT_EQ(exited.status, 2);
    EXPECT_EQ(exited.err,
              "plot: figures: gnuplot exited with status 3: line 1: bad; no figure was installed "
              "(draw them again with `plot job`)\n");
    EXPECT_EQ(slurp(dir / "job" / "figures" / "fitness.png"), "old png");
    EXPECT_EQ(slurp(dir / "job" / "figures" / "fitness.svg"), "old svg");
    EXPECT_EQ(temporariesIn(dir / "job" / "figures"), std::vector<std::string>{});
}

TEST(FigurePhase, BothFiguresAreInstalledTogetherOrNeitherIs)
{
    if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
    const fs::path dir = jobWithOldFigures("pair");
    const fs::path figures = dir / "job" / "figures";
    // gnuplot draws a whole PNG but the SVG is cut short (a full disk after the first figure): neither is installed.
    const std::string real = realGnuplot(dir);
    const Ended cut =
        runProgram(dir, PLOT_BIN, {"job"},
                   fakeGnuplot(dir,
                               "'" + real +
                                   "' \"$@\" || exit\nfor f in fitness.svg.tmp.*; do head -c 100 \"$f\" > \"$f.x\"; "
                                   "mv \"$f.x\" \"$f\"; done\n"));
    EXPECT_EQ(cut.status, 2);
    EXPECT_NE(
        cut.err.find(
            "plot: figures: gnuplot's fitness.svg is incomplete (100 bytes; a full disk?); no figure was installed"),
        std::string::npos)
        << cut.err;
    EXPECT_EQ(slurp(figures / "fitness.png"), "old png");
    EXPECT_EQ(slurp(figures / "fitness.svg"), "old svg");
    EXPECT_EQ(temporariesIn(figures), std::vector<std::string>{});

    // The PNG is swapped in, then the SVG cannot be (a folder in its place): the old PNG is put back.
    fs::remove(figures / "fitness.svg");
    fs::create_directories(figures / "fitness.svg" / "keep");
    const Ended blocked = runProgram(dir, PLOT_BIN, {"job"});
    EXPECT_EQ(blocked.status, 2);
    EXPECT_EQ(blocked.err,
              "plot: figures: cannot install " + (fs::path("job") / "figures" / "fitness.svg").string() +
                  ": Is a directory; no figure was installed (draw them again with `plot job`)\n");
    EXPECT_EQ(slurp(figures / "fitness.png"), "old png");
    EXPECT_EQ(temporariesIn(figures), std::vector<std::string>{});

    // Then both are replaced.
    fs::remove_all(figures / "fitness.svg");
    const Ended plot = runProgram(dir, PLOT_BIN, {"job"});
    ASSERT_EQ(plot.status, 0) << plot.err;
    EXPECT_GT(fs::file_size(figures / "fitness.png"), 1000u);
    EXPECT_NE(slurp(figures / "fitness.svg").find("</svg>"), std::string::npos);
    EXPECT_EQ(temporariesIn(figures), std::vector<std::string>{});
}

TEST(FigurePhase, PlotInterruptedWhileGnuplotRunsKeepsTheOldFiguresAndLeavesNoTemporary)
{
    const fs::path dir = jobWithOldFigures("plot-interrupted");
    const fs::path pidFile = dir / "gnuplot.pid";
    const Started plot = start(dir, PLOT_BIN, {"job"}, fakeGnuplot(dir, slowGnuplot(pidFile)), true);
    ASSERT_TRUE(waitFor([&] { return pidIn(pidFile) > 0; })) << slurp(plot.errPath);
    const pid_t gnuplot = pidIn(pidFile);
    kill(-plot.pid, SIGINT);
    const Ended ended = wait(plot);
    EXPECT_EQ(ended.status, 130) << ended.err;
    EXPECT_EQ(ended.err, "plot: figures: interrupted by signal 2; no figure was installed\n");
    EXPECT_TRUE(gone(gnuplot, 2.0));
    if (!gone(gnuplot, 0.0)) kill(gnuplot, SIGKILL);  // not to outlive a failed test
    EXPECT_EQ(slurp(dir / "job" / "figures" / "fitness.png"), "old png");
    EXPECT_EQ(temporariesIn(dir / "job" / "figures"), std::vector<std::string>{});
}

}  // namespace
