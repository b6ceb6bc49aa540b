// apps/study/main.cpp: `study run PLAN --out DIR`, `study run --resume DIR`, `study status DIR`: a study plan's
// jobs side by side, each a normal evolve job folder. Thin: the plan is study/study_conditions.h, the running
// study/study_runner.h; every job is the evolve binary itself.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <boost/program_options.hpp>

#include <nlohmann/json.hpp>

#include "cli/command_line.h"
#include "cli/stop_signals.h"
#include "cli/version.h"
#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/folder_lock.h"
#include "storage/folders.h"
#include "storage/json_text.h"
#include "storage/user_file.h"
#include "study/child_process.h"
#include "study/study_conditions.h"
#include "study/study_runner.h"

namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

std::atomic<int> g_stopSignal{0};  // the signal that asked the study to stop; a handler can reach nothing else

extern "C" void onStopSignal(int signal)
{
    int none = 0;
    if (!g_stopSignal.compare_exchange_strong(none, signal)) {
        // A second signal: stop at once; the jobs die with the study (their parent-death signal), resumable.
        ::signal(signal, SIG_DFL);
        ::raise(signal);
        return;
    }
    static const char text[] =
        "study: stopping every job after its generation in progress (send the signal again to stop at once)\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, text, sizeof text - 1);
}

const char* kUsage =
    "usage: study run PLAN --out DIR [--jobs N] [--threads-per-job T] [--dry-run] [--quiet] [options]\n"
    "       study run --resume DIR [--jobs N] [--threads-per-job T] [--dry-run] [--quiet]\n"
    "       study status DIR\n"
    "Runs a study plan (docs/REFERENCE.md, \"Study plan\"): every job a normal evolve job folder DIR/<folder>,\n"
    "jobs side by side (default: one-thread jobs, as many as cores). Run it again (or --resume DIR) to continue.\n"
    "Under mpirun or srun each task runs its share of the jobs. Exit status: 0 every job complete, 1 a job\n"
    "failed, 2 bad input, 128+N stopped by signal N (resumable).\n";

// A rank and a size from the variables mpirun or srun give each task (none: one task).
std::pair<int, int> launcherRank()
{
    const std::pair<const char*, const char*> pairs[] = {
        {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, {"PMI_RANK", "PMI_SIZE"}, {"SLURM_PROCID", "SLURM_NTASKS"}};
    for (const auto& [rank, size] : pairs) {
        const char* r = std::getenv(rank);
        const char* s = std::getenv(size);
        if (r != nullptr && s != nullptr && std::atoi(s) > 1) return {std::atoi(r), std::atoi(s)};
    }
    return {0, 1};
}

// Tasks of this launch on this node, which share its cores.
int localTasks()
{
    for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_STEP_TASKS_PER_NODE"})
        if (const char* v = std::getenv(name); v != nullptr && std::atoi(v) > 0) return std::atoi(v);
    return 1;
}

// The evolve binary: --evolve, else the build's apps/evolve/evolve or a sibling of this binary, else $PATH's.
std::string findEvolve(const std::string& given)
{
    if (!given.empty()) {
        if (::access(given.c_str(), X_OK) != 0) throw common::Error("--evolve " + given + ": not an executable");
        return given;
    }
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        for (const fs::path& candidate :
             {self.parent_path().parent_path() / "evolve" / "evolve", self.parent_path() / "evolve"})
            if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    if (const std::optional<std::string> onPath = study::findOnPath("evolve")) return *onPath;
    throw common::Error("cannot find the evolve binary (next to study, or on $PATH): give --evolve PATH");
}

std::string studyJsonPath(const std::string& dir) { return (fs::path(dir) / "study.json").string(); }

study::Study readStudyFolder(const std::string& dir)
{
    const std::string path = studyJsonPath(dir);
    if (!fs::exists(fs::symlink_status(path)))
        throw common::Error(dir + ": no study.json (not a study folder; start one with `study run PLAN --out DIR`)");
    return study::studyFromJson(
        storage::readFile(path, storage::maxFileBytes(storage::FileKind::StudyPlan), storage::PathOrigin::JobFolder),
        path);
}

int status(int argc, const char* const* argv)
{
    std::string dir;
    po::options_description flags("study status");
    flags.add_options()("help,h", "this text")("dir", po::value<std::string>(&dir)->required(), "the study folder");
    po::positional_options_description positional;
    positional.add("dir", 1);
    po::variables_map vm;
    cli::store(argc, argv, flags, vm, positional);
    if (vm.count("help")) {
        std::printf("usage: study status DIR\n");
        return 0;
    }
    po::notify(vm);
    std::printf("%s", study::statusText(readStudyFolder(dir), dir).c_str());
    return 0;
}

int run(int argc, const char* const* argv)
{
    std::string plan, out, resume, evolvePath, world;
    int jobs = 0, threadsPerJob = 1, runs = 0, generations = 0, population = 0, retestTrials = 0;
    int sensitivityRuns = 0;
    std::vector<std::string> sets;
    po::options_description flags("study run");
    flags.add_options()("help,h", "this text")("plan", po::value<std::string>(&plan)->value_name("PLAN"),
                                               "the study plan file")(
        "out", po::value<std::string>(&out)->value_name("DIR"), "the study folder (made if missing)")(
        "resume", po::value<std::string>(&resume)->value_name("DIR"), "continue the study in DIR (its study.json)")(
        "jobs", po::value<int>(&jobs)->value_name("N"), "jobs side by side (default: cores / --threads-per-job)")(
        "threads-per-job", po::value<int>(&threadsPerJob)->value_name("T"), "evolve --threads of each job (1)")(
        "dry-run", "print every job and the estimated cost; run nothing, write nothing")(
        "quiet", "a line per job started or ended, no progress view (for logs)")(
        "no-plot", "evolve --no-plot for every job")("no-report", "evolve --no-report for every job")(
        "world", po::value<std::string>(&world)->value_name("NAME|FILE"), "every job's world, above the plan's")(
        "set", po::value<std::vector<std::string>>(&sets)->value_name("KEY=VALUE"),
        "evolve --set for every job, after the plan's (repeatable)")("runs", po::value<int>(&runs)->value_name("N"),
                                                                     "evolve --runs for every job")(
        "generations", po::value<int>(&generations)->value_name("N"), "evolve --generations for every job")(
        "population", po::value<int>(&population)->value_name("N"), "evolve --population for every job")(
        "retest-trials", po::value<int>(&retestTrials)->value_name("N"), "evolve --retest-trials for every job")(
        "no-sensitivity", "a reproduction plan (assets/studies/*.json): its main jobs only")(
        "tiny-variants", "a reproduction plan: only its first tinyVariants sensitivity variants")(
        "sensitivity-runs", po::value<int>(&sensitivityRuns)->value_name("N"),
        "a reproduction plan: evolve --runs of its sensitivity jobs")(
        "evolve", po::value<std::string>(&evolvePath)->value_name("PATH"), "the evolve binary (default: the build's)");
    po::positional_options_description positional;
    positional.add("plan", 1);
    po::variables_map vm;
    cli::store(argc, argv, flags, vm, positional);
    if (vm.count("help")) {
        std::printf("%s\n", kUsage);
        std::ostringstream text;
        text << flags;
        std::printf("%s", text.str().c_str());
        return 0;
    }
    po::notify(vm);
    if (plan.empty() == resume.empty()) throw common::Error("give a PLAN with --out DIR, or --resume DIR");
    if (!plan.empty() && out.empty()) throw common::Error("--out DIR: required with a PLAN");
    if (!resume.empty() && !out.empty()) throw common::Error("--out: not with --resume (the study is in its folder)");
    const bool configuring = !world.empty() || !sets.empty() || runs || generations || population || retestTrials ||
        vm.count("no-sensitivity") || vm.count("tiny-variants") || sensitivityRuns;
    if (!resume.empty() && configuring)
        throw common::Error("--resume: the study's flags are in its study.json; give none of --world, --set, --runs, "
                            "--generations, --population, --retest-trials or the reproduction flags");
    if (threadsPerJob < 1 || threadsPerJob > 1024)
        throw common::Error("--threads-per-job " + std::to_string(threadsPerJob) + ": expected 1..1024");
    const auto [rank, ranks] = launcherRank();
    study::forgetLauncherEnvironment();  // a job's evolve is one process, not one rank of this launch
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (vm.count("jobs") && (jobs < 1 || jobs > 4096))
        throw common::Error("--jobs " + std::to_string(jobs) + ": expected 1..4096");
    if (!vm.count("jobs")) jobs = std::max(1, cores / std::max(1, ranks > 1 ? localTasks() : 1) / threadsPerJob);
    for (const auto& [flag, value] : {std::pair{"--runs", runs},
                                      {"--generations", generations},
                                      {"--population", population},
                                      {"--retest-trials", retestTrials},
                                      {"--sensitivity-runs", sensitivityRuns}})
        if (vm.count(flag + 2) && value < 1)
            throw common::Error(std::string(flag) + " " + std::to_string(value) + ": expected >= 1");

    std::string dir = resume.empty() ? out : resume;
    study::Study s;
    std::string source;
    if (!resume.empty()) {
        s = readStudyFolder(dir);
        source = studyJsonPath(dir);
    } else {
        source = plan;
        const std::string text = storage::readUserFile(plan, storage::FileKind::StudyPlan);
        const std::string folder = fs::path(plan).parent_path().string();
        const bool reproduction = vm.count("no-sensitivity") || vm.count("tiny-variants") || sensitivityRuns;
        if (reproduction) {
            study::ReproductionSelection selection;
            selection.sensitivity = !vm.count("no-sensitivity");
            selection.tiny = vm.count("tiny-variants") > 0;
            if (sensitivityRuns) selection.sensitivityRuns = sensitivityRuns;
            s = study::studyFromReproductionPlan(text, plan, selection);
        } else {
            s = study::parseStudy(text, plan, folder.empty() ? "." : folder);
        }
        if (!world.empty()) s.world = world;  // evolve takes --world once: the plan's is replaced
        if (runs) {
            s.runs = runs;
            for (study::StudyCondition& c : s.conditions) c.runs.reset();
        }
        for (const auto& [flag, value] :
             {std::pair{"--generations", generations}, {"--population", population}, {"--retest-trials", retestTrials}})
            if (value) s.extraFlags.insert(s.extraFlags.end(), {flag, std::to_string(value)});
        for (const std::string& setting : sets) s.extraFlags.insert(s.extraFlags.end(), {"--set", setting});
        study::expandJobs(s);
    }
    if (vm.count("no-plot") && std::find(s.runFlags.begin(), s.runFlags.end(), "--no-plot") == s.runFlags.end())
        s.runFlags.push_back("--no-plot");
    if (vm.count("no-report") && std::find(s.runFlags.begin(), s.runFlags.end(), "--no-report") == s.runFlags.end())
        s.runFlags.push_back("--no-report");
    const std::string evolve = findEvolve(evolvePath);
    // Every job resolved by evolve itself before anything is written: a bad preset, file, --set key or value.
    const std::vector<study::ResolvedJob> resolved = study::resolveJobs(s, evolve, source);
    if (vm.count("dry-run")) {
        std::printf(
            "%s",
            study::dryRunText(s, resolved, dir, std::min<int>(jobs, static_cast<int>(resolved.size())), threadsPerJob)
                .c_str());
        return 0;
    }

    // The study folder: made, locked (rank 0: each job's folder is locked by its own evolve), its study.json.
    std::error_code ec;
    if (!storage::createFolders(dir, ec)) throw common::Error("--out " + dir + ": cannot create: " + ec.message());
    storage::FolderLock lock;
    const std::string json = storage::dumpReadable(study::studyJson(s));
    if (rank == 0) {
        lock = storage::FolderLock(dir, (resume.empty() ? "--out " : "--resume ") + dir);
        const std::string path = studyJsonPath(dir);
        if (fs::exists(fs::symlink_status(path))) {
            // The same jobs (the run flags may change: they change no result, and are recorded anew).
            const nlohmann::json existing = study::studyJson(readStudyFolder(dir));
            const nlohmann::json wanted = study::studyJson(s);
            if (existing["jobs"] != wanted["jobs"] || existing["control"] != wanted["control"])
                throw common::Error("--out " + dir + ": holds another study (its study.json differs from " + plan +
                                    "): use another --out, or `study run --resume " + study::shellWord(dir) + "`");
        }
        storage::writeFileAtomic(path, json, storage::PathOrigin::JobFolder);
    }

    cli::handleStopSignals(onStopSignal);
    study::StudyRunOptions options;
    options.dir = dir;
    options.evolve = evolve;
    options.parallel = jobs;
    options.threadsPerJob = threadsPerJob;
    options.runFlags = s.runFlags;
    options.rank = rank;
    options.ranks = ranks;
    options.progress = vm.count("quiet") ? study::StudyProgress::Quiet
        : isatty(STDERR_FILENO) != 0     ? study::StudyProgress::Terminal
                                         : study::StudyProgress::Lines;
    options.stopRequest = &g_stopSignal;
    return study::runStudy(resolved, options);
}

int mainBody(int argc, char** argv)
{
    try {
        const std::string command = argc > 1 ? argv[1] : "";
        if (command == "--version") {
            std::printf("%s", cli::versionText("study").c_str());
            return 0;
        }
        if (command == "-h" || command == "--help") {
            std::printf("%s", kUsage);
            return 0;
        }
        if (command == "run") return run(argc - 1, argv + 1);
        if (command == "status") return status(argc - 1, argv + 1);
        std::fprintf(stderr, "study: %s\n%s",
                     command.empty() ? "a command is required" : ("unknown command '" + command + "'").c_str(), kUsage);
        return 2;
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("study");
    } catch (const po::error& e) {
        std::fprintf(stderr, "study: %s (see --help)\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "study: %s\n", e.what());
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("study", mainBody(argc, argv)); }
