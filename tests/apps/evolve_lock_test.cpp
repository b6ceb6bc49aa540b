// tests/apps/evolve_lock_test.cpp: one job per output folder (storage/folder_lock.h), with real processes: while
// a job runs (held stopped by SIGSTOP, so the test does not depend on the machine's speed), a second evolve on
// its folder (--out, --out --force, --resume) is refused with one line naming the folder and the holder's pid,
// and changes nothing; a killed job's lock does not block the next one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::slurp;
using Result = testing_support::ProcessResult;

fs::path scratch(const std::string& name)
{
    return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "lock", name);
}

Result run(const fs::path& cwd, const std::string& command) { return testing_support::runShell(cwd, command); }

const std::string kEvolve = EVOLVE_BIN;
// A small one-stage job of 6 generations, long enough to be caught running, short enough to finish in seconds.
const std::vector<std::string> kJob{"--experiment",  "monolithic-phototaxis",
                                    "--generations", "6",
                                    "--population",  "6",
                                    "--trials",      "2",
                                    "--set",         "stages.0.task.steps=40",
                                    "--set",         "stages.0.retests.0.trials=5",
                                    "--threads",     "1",
                                    "--quiet",       "--no-plot",
                                    "--no-report"};

std::string joined(const std::vector<std::string>& args)
{
    std::string line;
    for (const std::string& a : args) line += " " + a;
    return line;
}

// Every file of a folder with its content (the lock file's too).
std::map<std::string, std::string> snapshot(const fs::path& dir)
{
    std::map<std::string, std::string> files;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir))
        files[fs::relative(entry.path(), dir).string()] = entry.is_regular_file() ? slurp(entry.path()) : "<folder>";
    return files;
}

// The files whose content (or presence) differs between two snapshots, for a readable failure.
std::string changed(const std::map<std::string, std::string>& before, const std::map<std::string, std::string>& after)
{
    std::string names;
    for (const auto& [name, content] : before) {
        const auto it = after.find(name);
        if (it == after.end() || it->second != content) names += " " + name;
    }
    for (const auto& [name, content] : after)
        if (!before.count(name)) names += " +" + name;
    return names;
}

// A job started in the background; stopped (SIGSTOP) once `running()` holds, so it holds its folder while the
// test runs other jobs against it. Killed at the end if the test has not finished it.
class StoppedJob {
public:
    StoppedJob(const fs::path& cwd, const std::vector<std::string>& args, const std::function<bool(pid_t)>& running)
        : m_err(cwd / ".stderr-background")
    {
        m_pid = testing_support::startProcess(cwd, kEvolve, args, m_err);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!running(m_pid)) {
            int status = 0;
            if (waitpid(m_pid, &status, WNOHANG) == m_pid) {
                m_pid = -1;
                ADD_FAILURE() << "the job ended before it was seen running: " << slurp(m_err);
                return;
            }
            if (std::chrono::steady_clock::now() > deadline) {
                ADD_FAILURE() << "the job was not seen running within 120 s";
                break;
            }
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        kill(m_pid, SIGSTOP);
    }
    ~StoppedJob()
    {
        if (m_pid > 0) {
            kill(m_pid, SIGKILL);
            waitpid(m_pid, nullptr, 0);
        }
    }
    StoppedJob(const StoppedJob&) = delete;
    StoppedJob& operator=(const StoppedJob&) = delete;

    pid_t pid() const { return m_pid; }
    bool started() const { return m_pid > 0; }

    // Lets the job go on and waits for it; its exit status (-1 if a signal ended it).
    int finish()
    {
        kill(m_pid, SIGCONT);
        int status = 0;
        waitpid(m_pid, &status, 0);
        m_pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    // SIGKILL, as a crash or a cancelled cluster job would end it.
    void killHard()
    {
        kill(m_pid, SIGKILL);
        waitpid(m_pid, nullptr, 0);
        m_pid = -1;
    }
    std::string err() const { return slurp(m_err); }

private:
    fs::path m_err;
    pid_t m_pid = -1;
};

// The folder's lock file names `pid`: the job holds its folder.
bool holdsLock(const fs::path& job, pid_t pid) { return slurp(job / ".lock") == std::to_string(pid) + "\n"; }

// The one line a refused second job prints.
void expectRefused(const Result& r, const std::string& folder, pid_t holder)
{
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err, "evolve: " + folder + ": in use by another evolve job (pid " + std::to_string(holder) + ")\n");
}

TEST(EvolveLock, ASecondJobOnTheOutputFolderOfARunningOneIsRefusedAndWritesNothing)
{
    const fs::path dir = scratch("out");
    std::vector<std::string> first = kJob;
    first.insert(first.end(), {"--seed", "1", "--out", "job"});
    // Running: it holds the lock (or, built without one, has written its manifest).
    StoppedJob job(dir, first,
                   [&](pid_t pid) { return holdsLock(dir / "job", pid) || fs::exists(dir / "job" / "manifest.json"); });
    ASSERT_TRUE(job.started());
    const auto before = snapshot(dir / "job");

    expectRefused(run(dir, kEvolve + joined(kJob) + " --seed 2 --out job"), "--out job", job.pid());
    expectRefused(run(dir, kEvolve + joined(kJob) + " --seed 2 --out job --force"), "--out job", job.pid());
    EXPECT_EQ(changed(before, snapshot(dir / "job")), "") << "a refused job changed the folder";

    ASSERT_EQ(job.finish(), 0) << job.err();
    const nlohmann::json manifest = nlohmann::json::parse(slurp(dir / "job" / "manifest.json"));
    EXPECT_EQ(manifest["experiment"]["seed"], 1);
    EXPECT_TRUE(fs::exists(dir / "job" / "summary.json"));
    // Released at exit: the next job is refused for the folder's content, not for a lock.
    const Result after = run(dir, kEvolve + joined(kJob) + " --out job");
    EXPECT_EQ(after.status, 2);
    EXPECT_NE(after.err.find("--out job: folder exists and is not empty"), std::string::npos) << after.err;
}

TEST(EvolveLock, ASecondResumeOfARunningJobIsRefusedAndAKilledJobsLockDoesNotBlock)
{
    const fs::path dir = scratch("resume");
    std::vector<std::string> start = kJob;
    start.insert(start.end(), {"--out", "job", "--stop-after-generations", "2"});
    const Result stopped = run(dir, kEvolve + joined(start));
    ASSERT_EQ(stopped.status, 3) << stopped.err;
    const auto resumes = [&] { return nlohmann::json::parse(slurp(dir / "job" / "manifest.json"))["resumes"].size(); };

    const std::vector<std::string> resume{"--resume", "job", "--quiet", "--no-plot", "--no-report"};
    // Running: it has recorded its resume (under its lock).
    StoppedJob job(dir, resume, [&](pid_t) { return resumes() == 1; });
    ASSERT_TRUE(job.started());
    const auto before = snapshot(dir / "job");
    expectRefused(run(dir, kEvolve + joined(resume)), "--resume job", job.pid());
    expectRefused(run(dir, kEvolve + joined(kJob) + " --out job --force"), "--out job", job.pid());
    EXPECT_EQ(changed(before, snapshot(dir / "job")), "") << "a refused job changed the folder";

    // Killed, the job leaves its lock file with its pid in it; the lock itself died with the process.
    job.killHard();
    EXPECT_TRUE(fs::exists(dir / "job" / ".lock"));
    const Result resumed = run(dir, kEvolve + joined(resume));
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(resumes(), 2u);
    EXPECT_TRUE(fs::exists(dir / "job" / "summary.json"));
    EXPECT_EQ(slurp(dir / "job" / ".lock"), "");  // no holder once the job has ended
}

}  // namespace
