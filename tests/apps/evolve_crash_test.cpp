// tests/apps/evolve_crash_test.cpp: evolve survives being killed, a full disk and broken checkpoints.
// SIGKILL at random points (from a fixed seed) and --resume each time must end in the same files as an
// uninterrupted job, byte for byte apart from times; a write that fails keeps the last good checkpoint.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/fs.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/checkpoint_file.h"
#include "storage/experiment_file.h"
#include "storage/output_folder.h"
#include "support/job_folder.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::lines;
using testing_support::slurp;
using testing_support::spit;
using testing_support::withoutSeconds;

fs::path scratch(const std::string& name)
{
    return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "crash", name);
}

// A small two-stage experiment (L1 phototaxis, then L2 avoidance over the frozen L1, inherit best): 2 runs
// side by side on 2 threads, 12 generations a stage of 6 genomes x 2 trials of 40 steps, small re-tests.
const char* const kExperiment = R"({
  "name": "crash-test", "id": "T", "seed": 7, "runs": 2,
  "ga": {"population": 6, "elites": 2, "trials": 2},
  "stages": [
    {"name": "phototaxis", "controller": "L1", "task": {"kind": "phototaxis", "obstacles": 0, "steps": 40},
     "generations": 12, "retests": [{"name": "photo", "task": {"kind": "phototaxis", "obstacles": 0, "steps": 40}, "trials": 5}]},
    {"name": "avoidance", "controller": "L1+L2", "task": {"kind": "phototaxis", "obstacles": 4, "steps": 40},
     "generations": 12, "inherit": "best", "frozen": ["phototaxis"],
     "retests": [{"name": "photo-obstacles", "task": {"kind": "phototaxis", "obstacles": 4, "steps": 40}, "trials": 5}]}
  ]
})";

struct Outcome {
    bool killed = false;  // ended by our SIGKILL
    int status = -1;      // exit status otherwise
    std::string err;
};

// When to kill: once `ready()` holds (polled every millisecond; none: at once), `delay` later.
struct KillPlan {
    std::function<bool()> ready;
    std::chrono::microseconds delay{0};
};

// Runs evolve with `args` in `cwd`, killed with SIGKILL as `kill` says if it is given; `fileSizeLimit` > 0
// caps the size of any file the process writes (RLIMIT_FSIZE: writes beyond fail with EFBIG, as on a full
// disk, and work the same for root).
Outcome runEvolve(const fs::path& cwd, const std::vector<std::string>& args, const std::optional<KillPlan>& plan = {},
                  rlim_t fileSizeLimit = 0)
{
    const fs::path errPath = cwd / ".stderr";
    const pid_t pid = testing_support::startProcess(cwd, EVOLVE_BIN, args, errPath, [fileSizeLimit] {
        if (fileSizeLimit > 0) {
            signal(SIGXFSZ, SIG_IGN);  // survives exec: the write fails with EFBIG instead of killing evolve
            const rlimit limit{fileSizeLimit, fileSizeLimit};
            if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(122);
        }
    });
    if (plan) {
        int early = 0;
        bool exited = false;
        while (plan->ready && !plan->ready()) {
            if (waitpid(pid, &early, WNOHANG) == pid) {
                exited = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (exited) {
            Outcome outcome;
            outcome.status = WIFEXITED(early) ? WEXITSTATUS(early) : -1;
            outcome.err = slurp(errPath);
            return outcome;
        }
        std::this_thread::sleep_for(plan->delay);
        kill(pid, SIGKILL);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    Outcome outcome;
    outcome.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    outcome.err = slurp(errPath);
    return outcome;
}

// The job of a test: its experiment file and the command lines of a new job and of a resume. The same
// relative paths in every test folder, so the manifests' command lines agree.
const std::vector<std::string> kStart{"--config", "experiment.json", "--out",     "job",    "--threads",
                                      "2",        "--quiet",         "--no-plot", "--force"};
const std::vector<std::string> kResume{"--resume", "job", "--threads", "2", "--quiet", "--no-plot"};

fs::path prepare(const std::string& name)
{
    const fs::path dir = scratch(name);
    spit(dir / "experiment.json", kExperiment);
    return dir;
}

// The two job folders hold the same files with the same content (times masked), and every checkpoint
// loads (its checksum holds).
void expectSameOutputs(const fs::path& reference, const fs::path& job)
{
    testing_support::expectSameFiles(reference, job);
    const evolution::ExperimentConfig experiment =
        storage::experimentFromJson(nlohmann::json::parse(slurp(job / "manifest.json"))["experiment"], "manifest");
    for (const char* run : {"run-000", "run-001"})
        EXPECT_NO_THROW(storage::loadCheckpoint((job / run / "checkpoint.json").string(), experiment)) << run;
}

// An uninterrupted job and how long it took. One per test (ctest runs tests in parallel processes).
struct Reference {
    fs::path job;
    std::chrono::microseconds duration{0};
};

Reference reference()
{
    const fs::path dir =
        prepare(std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "-reference");
    const auto start = std::chrono::steady_clock::now();
    const Outcome outcome = runEvolve(dir, kStart);
    Reference r;
    r.duration = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start);
    EXPECT_EQ(outcome.status, 0) << outcome.err;
    r.job = dir / "job";
    return r;
}

// Generations finished so far by all runs of the job in `dir` (rows of the generations.csv files).
int finishedGenerations(const fs::path& job)
{
    int rows = 0;
    for (const char* run : {"run-000", "run-001"})
        rows += std::max(0, static_cast<int>(lines(slurp(job / run / "generations.csv")).size()) - 1);
    return rows;
}

TEST(EvolveCrash, KilledAtRandomPointsAndResumedEndsLikeAnUninterruptedJob)
{
    const Reference ref = reference();
    ASSERT_TRUE(fs::exists(ref.job / "summary.json"));
    const int total = finishedGenerations(ref.job);
    ASSERT_EQ(total, 48);  // 2 runs x 2 stages x 12 generations
    const fs::path dir = prepare("killed");
    std::mt19937_64 rng(20261215);
    // The first kill at a random time in the first 5% of a job (maybe before there is anything to resume);
    // then six kills, each once the job has passed a random generation (in increasing order) plus a random
    // part of one generation's time, so they land anywhere in a generation: evaluating, breeding, writing.
    const auto generationTime = ref.duration / total;
    std::vector<int> targets;
    std::uniform_int_distribution<int> generation(1, total - 4);
    while (targets.size() < 6) {
        const int g = generation(rng);
        if (std::find(targets.begin(), targets.end(), g) == targets.end()) targets.push_back(g);
    }
    std::sort(targets.begin(), targets.end());
    std::uniform_real_distribution<double> part(0.0, 1.0);
    std::vector<KillPlan> plans;
    plans.push_back({nullptr,
                     std::chrono::microseconds(
                         static_cast<long long>(part(rng) * 0.05 * static_cast<double>(ref.duration.count())))});
    for (const int target : targets) {
        const fs::path job = dir / "job";
        plans.push_back({[job, target] { return finishedGenerations(job) >= target; },
                         std::chrono::microseconds(
                             static_cast<long long>(part(rng) * static_cast<double>(generationTime.count())))});
    }
    int kills = 0, resumes = 0;
    for (std::size_t attempt = 0; attempt < plans.size(); ++attempt) {
        // Until the manifest exists there is nothing to resume: the job is started again, as a user would.
        const bool resume = fs::exists(dir / "job" / "manifest.json");
        const Outcome outcome = runEvolve(dir, resume ? kResume : kStart, plans[attempt]);
        resumes += resume ? 1 : 0;
        if (!outcome.killed) {
            ASSERT_EQ(outcome.status, 0) << "attempt " << attempt << ": " << outcome.err;
            break;  // it finished before the kill came
        }
        ++kills;
    }
    if (!fs::exists(dir / "job" / "summary.json")) {
        const bool resume = fs::exists(dir / "job" / "manifest.json");
        const Outcome last = runEvolve(dir, resume ? kResume : kStart);
        resumes += resume ? 1 : 0;
        ASSERT_EQ(last.status, 0) << last.err;
    }
    std::printf("killed %d times, resumed %d times (an uninterrupted job takes %.2f s)\n", kills, resumes,
                static_cast<double>(ref.duration.count()) / 1e6);
    EXPECT_GE(kills, 6) << "too few kills landed before the job finished: the test proved little";
    expectSameOutputs(ref.job, dir / "job");
    const nlohmann::json manifest = nlohmann::json::parse(slurp(dir / "job" / "manifest.json"));
    // A resume killed before it rewrote the manifest left no record.
    EXPECT_GE(manifest["resumes"].size(), 1u);
    EXPECT_LE(manifest["resumes"].size(), static_cast<std::size_t>(resumes));
    EXPECT_EQ(manifest["commandLine"], nlohmann::json::parse(slurp(ref.job / "manifest.json"))["commandLine"]);
}

// A stopped job (exit 3 after `generations` generations) and its checkpoints' bytes.
std::vector<std::string> stoppedJob(const fs::path& dir, int generations)
{
    std::vector<std::string> args = kStart;
    args.push_back("--stop-after-generations");
    args.push_back(std::to_string(generations));
    const Outcome outcome = runEvolve(dir, args);
    EXPECT_EQ(outcome.status, 3) << outcome.err;
    // Both runs go side by side, so each has done at least one generation by then.
    for (const char* run : {"run-000", "run-001"})
        EXPECT_TRUE(fs::exists(dir / "job" / run / "checkpoint.json")) << run;
    return {slurp(dir / "job" / "run-000" / "checkpoint.json"), slurp(dir / "job" / "run-001" / "checkpoint.json")};
}

TEST(EvolveCrash, ACorruptedCheckpointIsRefusedNamingTheFileAndLeftAsItWas)
{
    const fs::path dir = prepare("corrupted");
    const std::string good = stoppedJob(dir, 5)[0];
    const fs::path checkpoint = dir / "job" / "run-000" / "checkpoint.json";
    std::string bad = good;
    const std::size_t digit = bad.find_first_of("123456789", bad.find("\"weight\""));
    ASSERT_NE(digit, std::string::npos);
    bad[digit] = bad[digit] == '9' ? '8' : static_cast<char>(bad[digit] + 1);
    spit(checkpoint, bad);
    const Outcome outcome = runEvolve(dir, kResume);
    EXPECT_EQ(outcome.status, 2);
    EXPECT_NE(outcome.err.find("job/run-000/checkpoint.json: checksum mismatch: the checkpoint is corrupted"),
              std::string::npos)
        << outcome.err;
    EXPECT_EQ(slurp(checkpoint), bad);  // never overwritten, so nothing is lost if it can be repaired
}

TEST(EvolveCrash, ATruncatedCheckpointIsRefusedNamingTheFile)
{
    const fs::path dir = prepare("truncated");
    const std::string good = stoppedJob(dir, 5)[1];
    const fs::path checkpoint = dir / "job" / "run-001" / "checkpoint.json";
    spit(checkpoint, good.substr(0, good.size() / 2));
    const Outcome outcome = runEvolve(dir, kResume);
    EXPECT_EQ(outcome.status, 2);
    EXPECT_NE(outcome.err.find("job/run-001/checkpoint.json: not valid JSON (truncated or corrupted?) at byte "),
              std::string::npos)
        << outcome.err;
    EXPECT_EQ(slurp(checkpoint), good.substr(0, good.size() / 2));
}

TEST(EvolveCrash, ABrokenManifestIsRefusedNamingTheFile)
{
    const fs::path dir = prepare("manifest");
    stoppedJob(dir, 2);
    const std::string good = slurp(dir / "job" / "manifest.json");
    spit(dir / "job" / "manifest.json", good.substr(0, good.size() - 20));
    Outcome outcome = runEvolve(dir, kResume);
    EXPECT_EQ(outcome.status, 2);
    EXPECT_NE(outcome.err.find("job/manifest.json: not valid JSON (truncated or corrupted?) at byte "),
              std::string::npos)
        << outcome.err;
    nlohmann::json manifest = nlohmann::json::parse(good);
    manifest["threads"] = 1e300;  // get<int>() would cast it without a range check
    spit(dir / "job" / "manifest.json", manifest.dump());
    outcome = runEvolve(dir, kResume);
    EXPECT_EQ(outcome.status, 2);
    EXPECT_EQ(outcome.err, "evolve: job/manifest.json: threads: expected an integer in 1..1024, got 1e+300\n");
}

// Runs evolve with `args` in `cwd` under a cap on its address space (RLIMIT_AS), so an allocation beyond it
// fails with std::bad_alloc as it does under a container's or a cluster's memory limit.
Outcome runEvolveWithMemoryLimit(const fs::path& cwd, const std::vector<std::string>& args, rlim_t bytes)
{
    const fs::path errPath = cwd / ".stderr";
    const pid_t pid = testing_support::startProcess(cwd, EVOLVE_BIN, args, errPath, [bytes] {
        const rlimit limit{bytes, bytes};
        if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(122);
    });
    int status = 0;
    waitpid(pid, &status, 0);
    Outcome outcome;
    outcome.killed = WIFSIGNALED(status);
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    outcome.err = slurp(errPath);
    return outcome;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizers reserve terabytes of address space: no RLIMIT_AS for them
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

TEST(EvolveCrash, RunningOutOfMemoryIsOneLineAndExit2AndWritesNothing)
{
    if (kSanitized) GTEST_SKIP() << "RLIMIT_AS does not work under the sanitizers";
    const fs::path dir = scratch("out-of-memory");
    // A layer file under the 16 MiB a layer file may have whose parse needs about 500 MB: 5 million empty
    // objects, each a map of its own. Before, evolve printed "evolve: std::bad_alloc".
    std::string text = R"({"format": "layered-evolution-layer", "pad": [{})";
    text.reserve(15u << 20);
    while (text.size() < (15u << 20)) text += ",{}";
    text += "]}";
    spit(dir / "layer.json", text);
    const Outcome out = runEvolveWithMemoryLimit(
        dir, {"--experiment", "layered", "--base-layers", "layer.json", "--out", "job", "--quiet"}, rlim_t{256} << 20);
    EXPECT_FALSE(out.killed) << out.err;
    EXPECT_EQ(out.status, 2) << out.err;
    EXPECT_EQ(out.err.rfind("evolve: out of memory (", 0), 0u) << out.err;
    EXPECT_EQ(out.err.find('\n'), out.err.size() - 1) << "one line: " << out.err;
    EXPECT_FALSE(fs::exists(dir / "job"));
}

TEST(EvolveCrash, AFullDiskStopsWithAClearErrorAndKeepsTheLastGoodCheckpoint)
{
    const fs::path dir = prepare("full-disk");
    const std::vector<std::string> before = stoppedJob(dir, 4);
    // A checkpoint's size does not grow with the generations, so the limit goes below it; it stays above the
    // manifest's (rewritten first, with one more resume record) and generations.csv's, so the checkpoint fails.
    const rlim_t limit = std::min(before[0].size(), before[1].size()) * 9 / 10;
    ASSERT_LT(slurp(dir / "job" / "manifest.json").size() + 1000, limit);
    ASSERT_LT(slurp(dir / "job" / "run-000" / "generations.csv").size() + 1000, limit);
    const Outcome full = runEvolve(dir, kResume, std::nullopt, limit);
    EXPECT_EQ(full.status, 2) << full.err;
    EXPECT_NE(full.err.find("checkpoint.json: File too large"), std::string::npos) << full.err;
    EXPECT_EQ(full.err.find('\n'), full.err.size() - 1) << "one line: " << full.err;
    EXPECT_EQ(slurp(dir / "job" / "run-000" / "checkpoint.json"), before[0]);
    EXPECT_EQ(slurp(dir / "job" / "run-001" / "checkpoint.json"), before[1]);
    for (const std::string& file : testing_support::listing(dir / "job"))
        EXPECT_EQ(file.find(".tmp."), std::string::npos) << "a temporary was left: " << file;
    // Once there is room again the job finishes as if nothing had happened.
    const Outcome resumed = runEvolve(dir, kResume);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    expectSameOutputs(reference().job, dir / "job");
}

// Makes a folder unwritable for the test process: chmod 0555, which root ignores, so as root the
// immutable attribute (chattr +i) instead. Undone on destruction.
class UnwritableFolder {
public:
    explicit UnwritableFolder(const fs::path& folder) : m_folder(folder)
    {
        if (geteuid() != 0) {
            fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec, fs::perm_options::replace);
            m_done = true;
            return;
        }
        m_done = setImmutable(true);
    }
    ~UnwritableFolder()
    {
        if (!m_done) return;
        if (geteuid() != 0)
            fs::permissions(m_folder, fs::perms::owner_all, fs::perm_options::replace);
        else
            setImmutable(false);
    }
    UnwritableFolder(const UnwritableFolder&) = delete;
    UnwritableFolder& operator=(const UnwritableFolder&) = delete;

    /// False when neither way works here (root on a file system without the attribute).
    bool done() const { return m_done; }

private:
    bool setImmutable(bool on) const
    {
        const int fd = open(m_folder.c_str(), O_RDONLY | O_DIRECTORY);
        if (fd < 0) return false;
        int flags = 0;
        bool ok = ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
        flags = on ? (flags | FS_IMMUTABLE_FL) : (flags & ~FS_IMMUTABLE_FL);
        ok = ok && ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
        close(fd);
        return ok;
    }

    fs::path m_folder;
    bool m_done = false;
};

TEST(EvolveCrash, AnUnwritableRunFolderStopsWithAClearErrorAndKeepsTheLastGoodCheckpoint)
{
    const fs::path dir = prepare("unwritable");
    const std::vector<std::string> before = stoppedJob(dir, 4);
    Outcome outcome;
    {
        const UnwritableFolder guard(dir / "job" / "run-001");
        if (!guard.done()) GTEST_SKIP() << "cannot make a folder unwritable here (root without chattr +i support)";
        outcome = runEvolve(dir, kResume);
    }
    EXPECT_EQ(outcome.status, 2) << outcome.err;
    EXPECT_NE(outcome.err.find("cannot write job/run-001/"), std::string::npos) << outcome.err;
    EXPECT_TRUE(outcome.err.find("Permission denied") != std::string::npos ||
                outcome.err.find("Operation not permitted") != std::string::npos)
        << outcome.err;
    EXPECT_EQ(slurp(dir / "job" / "run-001" / "checkpoint.json"), before[1]);
    const Outcome resumed = runEvolve(dir, kResume);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    expectSameOutputs(reference().job, dir / "job");
}

TEST(EvolveCrash, AFileWhereTheOutputFolderShouldBeIsRefused)
{
    const fs::path dir = prepare("file-for-folder");
    spit(dir / "job", "not a folder\n");
    const Outcome outcome = runEvolve(dir, kStart);
    EXPECT_EQ(outcome.status, 2);
    EXPECT_NE(outcome.err.find("--out job: exists and is not a folder"), std::string::npos) << outcome.err;
    EXPECT_EQ(slurp(dir / "job"), "not a folder\n");
}

TEST(EvolveCrash, ResumeRemovesTheTemporariesAKilledWriterLeft)
{
    const fs::path dir = prepare("temporaries");
    stoppedJob(dir, 3);
    spit(dir / "job" / "manifest.json.tmp.99999", "{\"half");
    spit(dir / "job" / "run-000" / "checkpoint.json.tmp.12345", "{\"format\": \"layered-evo");
    spit(dir / "job" / "run-000" / "notes.tmp.txt", "mine");    // not a temporary of ours: kept
    spit(dir / "job" / "run-000" / "notes.tmp.2", "mine too");  // named like one, but of no file a job writes
    spit(dir / "job" / "data.tmp.7", "and mine");
    const Outcome outcome = runEvolve(dir, kResume);
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_FALSE(fs::exists(dir / "job" / "manifest.json.tmp.99999"));
    EXPECT_FALSE(fs::exists(dir / "job" / "run-000" / "checkpoint.json.tmp.12345"));
    EXPECT_TRUE(fs::exists(dir / "job" / "run-000" / "notes.tmp.txt"));
    EXPECT_EQ(slurp(dir / "job" / "run-000" / "notes.tmp.2"), "mine too");
    EXPECT_EQ(slurp(dir / "job" / "data.tmp.7"), "and mine");
}

// Temporaries (`<file>.tmp.<digits>`) anywhere in the job folder.
std::vector<std::string> temporaries(const fs::path& job)
{
    std::vector<std::string> found;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(job)) {
        const std::string name = entry.path().filename().string();
        const std::size_t dot = name.rfind(".tmp.");
        if (dot != std::string::npos && dot + 5 < name.size() &&
            name.find_first_not_of("0123456789", dot + 5) == std::string::npos)
            found.push_back(fs::relative(entry.path(), job).string());
    }
    return found;
}

// Starts evolve, sends `signal` once the job's runs have `rows` generations between them, and waits for it.
Outcome signalledEvolve(const fs::path& dir, const std::vector<std::string>& args, int signal, int rows)
{
    const fs::path errPath = dir / ".stderr";
    const pid_t pid = testing_support::startProcess(dir, EVOLVE_BIN, args, errPath, [] {
        // A shell's background job inherits SIGINT ignored, and evolve keeps an ignored signal ignored.
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
    });
    int status = 0;
    bool exited = false;
    while (!(exited = waitpid(pid, &status, WNOHANG) == pid) && finishedGenerations(dir / "job") < rows)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!exited) {
        kill(pid, signal);
        waitpid(pid, &status, 0);
    }
    Outcome outcome;
    outcome.killed = WIFSIGNALED(status);
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    outcome.err = slurp(errPath);
    return outcome;
}

TEST(EvolveCrash, SigintAndSigtermStopAfterTheGenerationWithTheResumeCommandAndNoTemporaries)
{
    // 40 generations a stage (160 in all), so each signal lands well before the job's end.
    std::vector<std::string> start = kStart;
    start.insert(start.end(), {"--generations", "40"});
    const fs::path refDir = prepare("signalled-reference");
    ASSERT_EQ(runEvolve(refDir, start).status, 0);
    const fs::path dir = prepare("signalled");
    const Outcome interrupted = signalledEvolve(dir, start, SIGINT, 5);
    EXPECT_FALSE(interrupted.killed) << "ended by the signal, not by the handler";
    EXPECT_EQ(interrupted.status, 128 + SIGINT) << interrupted.err;
    EXPECT_NE(interrupted.err.find("evolve: interrupted: continue with `evolve --resume job`\n"), std::string::npos)
        << interrupted.err;
    EXPECT_EQ(temporaries(dir / "job"), std::vector<std::string>{});
    EXPECT_FALSE(fs::exists(dir / "job" / "summary.json"));
    const int stoppedAt = finishedGenerations(dir / "job");
    EXPECT_GE(stoppedAt, 5);
    EXPECT_LT(stoppedAt, 160);

    const Outcome terminated = signalledEvolve(dir, kResume, SIGTERM, stoppedAt + 40);
    EXPECT_FALSE(terminated.killed);
    EXPECT_EQ(terminated.status, 128 + SIGTERM) << terminated.err;
    EXPECT_NE(terminated.err.find("evolve: interrupted: continue with `evolve --resume job`\n"), std::string::npos)
        << terminated.err;
    EXPECT_EQ(temporaries(dir / "job"), std::vector<std::string>{});
    EXPECT_LT(finishedGenerations(dir / "job"), 160);

    const Outcome resumed = runEvolve(dir, kResume);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    expectSameOutputs(refDir / "job", dir / "job");
}

TEST(EvolveCrash, ARefusedResumeLeavesTheManifestAsItWas)
{
    // Before, each refused resume added a resume record to manifest.json (three refusals, three records).
    const fs::path dir = prepare("refused-resume");
    const std::string good = stoppedJob(dir, 5)[1];
    const fs::path checkpoint = dir / "job" / "run-001" / "checkpoint.json";
    spit(checkpoint, good.substr(0, good.size() / 2));
    const std::string manifest = slurp(dir / "job" / "manifest.json");
    for (int attempt = 0; attempt < 3; ++attempt) {
        const Outcome outcome = runEvolve(dir, kResume);
        EXPECT_EQ(outcome.status, 2) << outcome.err;
        EXPECT_NE(outcome.err.find("job/run-001/checkpoint.json"), std::string::npos) << outcome.err;
    }
    EXPECT_EQ(slurp(dir / "job" / "manifest.json"), manifest);
    // Repaired, the job resumes and records that one resume.
    spit(checkpoint, good);
    ASSERT_EQ(runEvolve(dir, kResume).status, 0);
    EXPECT_EQ(nlohmann::json::parse(slurp(dir / "job" / "manifest.json"))["resumes"].size(), 1u);
}

// A new job's command line without --force: what a user types again after a job died at its start.
std::vector<std::string> startWithoutForce()
{
    std::vector<std::string> args = kStart;
    args.erase(std::find(args.begin(), args.end(), "--force"));
    return args;
}

TEST(EvolveCrash, WhatAJobKilledBeforeItsManifestLeavesIsStartedAgainWithAClearMessage)
{
    // What a job killed in its first milliseconds leaves: its lock, the write probe (or its temporary), a
    // manifest's temporary. Before, --resume said "cannot read job/manifest.json" and --out "folder not empty".
    const std::vector<std::vector<std::string>> leftovers{{".lock"},
                                                          {".lock", "manifest.json.tmp.4242"},
                                                          {".lock", ".evolve-write-test.tmp.4242"},
                                                          {".lock", ".evolve-write-test"},
                                                          {}};
    for (const std::vector<std::string>& files : leftovers) {
        const fs::path dir = prepare("killed-at-start");
        fs::create_directories(dir / "job");
        for (const std::string& file : files)
            spit(dir / "job" / file, file == ".lock" ? "4242\n" : "{\"format\": \"lay");
        const Outcome resumed = runEvolve(dir, kResume);
        EXPECT_EQ(resumed.status, 2) << resumed.err;
        EXPECT_EQ(resumed.err,
                  "evolve: --resume job: nothing to continue: the job that made this folder was stopped before it "
                  "wrote its manifest.json; start it again with --out job\n");
        const Outcome again = runEvolve(dir, startWithoutForce());
        EXPECT_EQ(again.status, 0) << again.err;
        EXPECT_TRUE(fs::exists(dir / "job" / "summary.json"));
        for (const std::string& file : files) {
            if (file == ".lock") continue;
            EXPECT_FALSE(fs::exists(dir / "job" / file)) << file;
        }
    }
    // A folder that is no job's is named as such.
    const fs::path dir = prepare("not-a-job");
    fs::create_directories(dir / "job");
    spit(dir / "job" / "notes.txt", "mine");
    const Outcome resumed = runEvolve(dir, kResume);
    EXPECT_EQ(resumed.err, "evolve: --resume job: no manifest.json: not the output folder of an evolve job\n");
}

TEST(EvolveCrash, AJobKilledInItsFirstMillisecondsIsResumedOrStartedAgainToTheSameResult)
{
    const Reference ref = reference();
    std::mt19937 random(2026);
    for (int attempt = 0; attempt < 8; ++attempt) {
        const fs::path dir = prepare("killed-early-" + std::to_string(attempt));
        // Even attempts: 0 to 12 ms after the start (before, at or just after the folder, the lock and the
        // manifest); odd ones: 0 to 200 us after the lock file appears (between the lock and the manifest).
        const bool atLock = attempt % 2 == 1;
        const std::chrono::microseconds delay(std::uniform_int_distribution<int>(0, atLock ? 200 : 12000)(random));
        const fs::path lock = dir / "job" / ".lock";
        KillPlan plan{{}, delay};
        if (atLock) plan.ready = [lock] { return fs::exists(lock); };
        const Outcome killed = runEvolve(dir, startWithoutForce(), plan);
        const bool started = fs::exists(dir / "job" / "manifest.json");
        const Outcome finished = runEvolve(dir, started ? kResume : startWithoutForce());
        ASSERT_EQ(finished.status, 0) << "killed after " << delay.count() << " us ("
                                      << (killed.killed ? "killed" : "ended") << ", manifest "
                                      << (started ? "written" : "not written") << "): " << finished.err;
        expectSameOutputs(ref.job, dir / "job");
    }
}

}  // namespace
