// tests/study/child_process_test.cpp: a helper program run without a shell, in its own process group, dying
// with the thread that started it, reported by how it ended (study/child_process.h).
#include "study/child_process.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "support/process.h"

namespace study {
namespace {

namespace fs = std::filesystem;
using testing_support::gone;
using testing_support::processGroup;

fs::path scratch(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-child-process-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& path)
{
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

TEST(ChildProcess, ArgumentsReachTheProgramAsTheyAreWithoutAShell)
{
    const fs::path dir = scratch("no-shell");
    const ChildResult result =
        runChild("/bin/echo", {"`touch bq`", "$(touch dollar)", "a;touch semi", "'\"\\"}, dir.string());
    ASSERT_EQ(result.end, ChildResult::End::Exited) << result.error;
    EXPECT_EQ(result.code, 0);
    EXPECT_EQ(result.output, "`touch bq` $(touch dollar) a;touch semi '\"\\\n");
    EXPECT_TRUE(fs::is_empty(dir));  // nothing ran; the child ran in `dir`
}

TEST(ChildProcess, ExitStatusAndOutputAreReported)
{
    const fs::path dir = scratch("exit");
    const ChildResult result = runChild("/bin/sh", {"-c", "pwd; echo oops >&2; exit 3"}, dir.string());
    ASSERT_EQ(result.end, ChildResult::End::Exited);
    EXPECT_EQ(result.code, 3);
    EXPECT_EQ(result.output, fs::canonical(dir).string() + "\noops\n");
    EXPECT_EQ(describeEnd(result), "exited with status 3");
}

TEST(ChildProcess, AChildKilledByASignalIsReportedAsSuchNotAsAnExitStatus)
{
    const ChildResult result = runChild("/bin/sh", {"-c", "kill -KILL $$"}, ".");
    ASSERT_EQ(result.end, ChildResult::End::Signalled);
    EXPECT_EQ(result.code, SIGKILL);
    EXPECT_EQ(describeEnd(result), "was killed by signal 9 (Killed)");
}

TEST(ChildProcess, AProgramThatCannotRunIsNotStartedWithTheReason)
{
    const ChildResult missing = runChild("/nonexistent/gnuplot", {}, ".");
    EXPECT_EQ(missing.end, ChildResult::End::NotStarted);
    EXPECT_EQ(missing.error, "cannot run /nonexistent/gnuplot: No such file or directory");
    const ChildResult folder = runChild("/bin/true", {}, "/nonexistent-folder");
    EXPECT_EQ(folder.end, ChildResult::End::NotStarted);
    EXPECT_EQ(folder.error, "cannot enter the folder for /bin/true: No such file or directory");
}

TEST(ChildProcess, FindOnPathFollowsPathLikeExecvp)
{
    const fs::path dir = scratch("path");
    std::ofstream(dir / "tool") << "#!/bin/sh\n";
    EXPECT_EQ(findOnPath("tool"), std::nullopt);  // not on PATH
    const std::string old = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", ("/nonexistent:" + dir.string()).c_str(), 1);
    EXPECT_EQ(findOnPath("tool"), std::nullopt);  // not executable
    fs::permissions(dir / "tool", fs::perms::owner_all);
    EXPECT_EQ(findOnPath("tool"), (dir / "tool").string());
    setenv("PATH", old.c_str(), 1);
}

TEST(ChildProcess, AStopRequestKillsTheChildsWholeGroupAtOnce)
{
    const fs::path dir = scratch("stop");
    std::atomic<int> stop{0};
    std::thread signaller([&] {
        // Once the child and its grandchild run (the file holds both pids), as a signal handler would.
        for (int i = 0; i < 500 && slurp(dir / "pids").find('\n') == std::string::npos; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        stop = SIGINT;
    });
    const auto start = std::chrono::steady_clock::now();
    const ChildResult result =
        runChild("/bin/sh", {"-c", "sleep 30 & echo $$ $! > pids.tmp; mv pids.tmp pids; wait"}, dir.string(), &stop);
    signaller.join();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
    ASSERT_EQ(result.end, ChildResult::End::Interrupted);
    EXPECT_EQ(result.code, SIGINT);
    std::istringstream pids(slurp(dir / "pids"));
    pid_t shell = 0, sleeper = 0;
    pids >> shell >> sleeper;
    ASSERT_GT(sleeper, 0);
    EXPECT_TRUE(gone(shell, 0.0));
    EXPECT_TRUE(gone(sleeper, 2.0)) << "the grandchild, in the child's group, survived";
}

TEST(ShellWord, APathIsShownAsItIsOrSingleQuotedSoThatPastingItRunsNothing)
{
    EXPECT_EQ(shellWord("job"), "job");
    EXPECT_EQ(shellWord("results/layered-2026-12-25T02:10:00Z"), "results/layered-2026-12-25T02:10:00Z");
    EXPECT_EQ(shellWord("my job"), "'my job'");
    EXPECT_EQ(shellWord("$(touch x)`y`"), "'$(touch x)`y`'");
    EXPECT_EQ(shellWord("it's"), "'it'\\''s'");
    EXPECT_EQ(shellWord(""), "''");
    // What a shell makes of the quoted word is the word itself.
    const fs::path dir = scratch("shell-word");
    const std::string hostile = "a'b\"c$(touch x)`touch y`\\\n;&|*";
    const ChildResult echoed = runChild("/bin/sh", {"-c", "printf %s " + shellWord(hostile)}, dir.string());
    EXPECT_EQ(echoed.output, hostile);
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ChildProcess, TheChildHasItsOwnProcessGroupAndDiesWithAKilledParent)
{
    const fs::path dir = scratch("orphan");
    // A process that runs a child and is then killed with SIGKILL, as evolve is by kill -9.
    const pid_t parent = fork();
    ASSERT_GE(parent, 0);
    if (parent == 0) {
        runChild("/bin/sh", {"-c", "echo $$ > pid.tmp; mv pid.tmp pid; exec sleep 30"}, dir.string());
        _exit(0);
    }
    pid_t child = 0;
    for (int i = 0; i < 500 && child == 0; ++i) {
        std::istringstream(slurp(dir / "pid")) >> child;
        if (child == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_GT(child, 0);
    EXPECT_EQ(processGroup(child), child);
    EXPECT_NE(processGroup(child), getpgrp());
    kill(parent, SIGKILL);
    int status = 0;
    waitpid(parent, &status, 0);
    EXPECT_TRUE(gone(child, 2.0)) << "the child outlived its killed parent";
    if (!gone(child, 0.0)) kill(child, SIGKILL);
}

}  // namespace
}  // namespace study
