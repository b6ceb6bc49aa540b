// study/src/study_runner.cpp: a study's jobs as `evolve` child processes, side by side, with one progress view.
// Each job is evolve itself (so each job folder is what `evolve` with the same flags writes, and resumes as one);
// the study only decides which job runs when, and reads the folders' state back from disk.
#include "study/study_runner.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/folders.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"
#include "study/child_process.h"

extern char** environ;

namespace study {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Robot steps per second of one thread in an evolving job, for `study run --dry-run` before anything of the study has
// run: measured on the 2-core development machine (CPU time of `study run` on the README's layered plan, 7.8 million
// steps in 21 s, and of scripts/study-throughput.sh's monolithic jobs, 40 million in 109 s). A rate measured on the
// study's own folders replaces it as soon as they hold generations.
constexpr double kBenchStepsPerSecond = 370000.0;
constexpr const char* kBenchOrigin =
    "bench figure: 370000 steps/s per thread, measured on the 2-core development machine; none measured here yet";

// A child: `evolve ARGS`, its own process group, SIGKILL when this thread dies (a SIGKILLed study takes its jobs
// with it, each left resumable), stdout and stderr to `output`. Only async-signal-safe calls after the fork.
pid_t spawn(const std::string& executable, const std::vector<std::string>& args, int output)
{
    std::vector<std::string> words{executable};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw common::Error(std::string("cannot start ") + executable + ": " + std::strerror(errno));
    if (pid == 0) {
        ::setpgid(0, 0);
        if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
        if (null < 0 || ::dup2(null, STDIN_FILENO) < 0 || ::dup2(output, STDOUT_FILENO) < 0 ||
            ::dup2(output, STDERR_FILENO) < 0)
            ::_exit(127);
        ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
        ::execv(executable.c_str(), argv.data());
        static const char text[] = "study: cannot run evolve\n";
        [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, text, sizeof text - 1);
        ::_exit(127);
    }
    ::setpgid(pid, pid);  // also here, so a signal sent at once reaches the group
    return pid;
}

int waitFor(pid_t pid)
{
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    return status;
}

std::string describeStatus(int status)
{
    if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status))
        return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
    return "ended with wait status " + std::to_string(status);
}

// `evolve ARGS` to its end, its output captured (an anonymous memory file: no size limit, nothing on disk).
std::pair<int, std::string> runCaptured(const std::string& evolve, const std::vector<std::string>& args)
{
    const int fd = ::memfd_create("evolve-output", MFD_CLOEXEC);
    if (fd < 0) throw common::Error(std::string("cannot capture evolve's output: ") + std::strerror(errno));
    const int status = waitFor(spawn(evolve, args, fd));
    std::string output;
    ::lseek(fd, 0, SEEK_SET);
    char buffer[65536];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) output.append(buffer, static_cast<std::size_t>(n));
    ::close(fd);
    return {status, output};
}

JobCost costOf(const evolution::ExperimentConfig& e)
{
    JobCost cost;
    cost.runs = e.runs;
    for (const evolution::StageConfig& s : e.stages) {
        const std::int64_t trials = std::int64_t{s.generations} * e.ga.population * e.ga.trials;
        cost.generations += s.generations;
        cost.trials += trials;
        cost.steps += trials * s.task.steps;
        for (const evolution::Retest& r : s.retests) {
            cost.trials += r.trials;
            cost.steps += std::int64_t{r.trials} * r.task.steps;
        }
    }
    cost.generations *= e.runs;
    cost.trials *= e.runs;
    cost.steps *= e.runs;
    return cost;
}

std::string jobDir(const std::string& dir, const StudyJob& job) { return (fs::path(dir) / job.folder).string(); }

// Every folder on the way to a job's folder, made as a job makes its own (never through a link).
void makeParents(const std::string& dir, const std::string& folder)
{
    fs::path path(dir);
    const fs::path relative(folder);
    for (auto it = relative.begin(); it != relative.end(); ++it) {
        if (std::next(it) == relative.end()) break;
        path /= *it;
        storage::createJobSubfolder(path.string());
    }
    std::error_code ec;
    const fs::path last = fs::path(dir) / folder;
    if (fs::is_symlink(fs::symlink_status(last, ec)))
        throw common::Error(last.string() + " is a symbolic link, not a folder: remove it");
}

std::string duration(double seconds)
{
    if (!(seconds >= 0.0) || seconds > 1e9) return "?";
    const long s = static_cast<long>(seconds + 0.5);
    char text[64];
    if (s >= 86400)
        std::snprintf(text, sizeof text, "%ldd %ldh", s / 86400, s % 86400 / 3600);
    else if (s >= 3600)
        std::snprintf(text, sizeof text, "%ldh %02ldm", s / 3600, s % 3600 / 60);
    else if (s >= 60)
        std::snprintf(text, sizeof text, "%ldm %02lds", s / 60, s % 60);
    else
        std::snprintf(text, sizeof text, "%lds", s);
    return text;
}

std::string logPath(const std::string& dir, const StudyJob& job)
{
    return (fs::path(dir) / "logs" / (fileSafe(job.folder) + ".log")).string();
}

std::string joined(const std::vector<std::string>& words)
{
    std::string text;
    for (const std::string& w : words) text += (text.empty() ? "" : " ") + shellWord(w);
    return text;
}

}  // namespace

std::vector<ResolvedJob> resolveJobs(const Study& study, const std::string& evolve, const std::string& source)
{
    std::vector<ResolvedJob> resolved;
    for (const StudyJob& job : study.jobs) {
        std::vector<std::string> args = job.flags;
        args.push_back("--dry-run");
        const auto [status, output] = runCaptured(evolve, args);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::string message = output;
            while (!message.empty() && message.back() == '\n') message.pop_back();
            if (message.rfind("evolve: ", 0) == 0) message = message.substr(8);
            if (message.empty()) message = "evolve " + describeStatus(status);
            throw common::Error(source + ": job \"" + job.label + "\": " + message);
        }
        const evolution::ExperimentConfig experiment =
            storage::parseExperiment(output, "evolve --dry-run of job \"" + job.label + "\"");
        resolved.push_back({job, costOf(experiment)});
    }
    return resolved;
}

JobState jobState(const std::string& folder)
{
    std::error_code ec;
    if (!fs::is_regular_file(fs::symlink_status(fs::path(folder) / "manifest.json", ec))) return JobState::NotStarted;
    try {
        const storage::Manifest manifest = storage::loadManifest(folder);
        if (!manifest.endTime.empty() && fs::is_regular_file(fs::symlink_status(fs::path(folder) / "summary.json", ec)))
            return JobState::Complete;
    } catch (const common::Error&) {
        // Unreadable: evolve --resume says why.
    }
    return JobState::Started;
}

namespace {

// The rows of a run's generations.csv, and the sum of their last column (seconds).
std::pair<std::int64_t, double> generationRows(const std::string& csv)
{
    std::string text;
    try {
        text = storage::readFile(csv, storage::kMaxReadBytes, storage::PathOrigin::JobFolder);
    } catch (const common::Error&) {
        return {0, 0.0};
    }
    std::int64_t rows = -1;  // the header
    double seconds = 0.0;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos) break;  // a row being written
        if (rows >= 0) {
            const std::size_t comma = text.rfind(',', end);
            if (comma != std::string::npos && comma >= start) seconds += std::atof(text.c_str() + comma + 1);
        }
        ++rows;
        start = end + 1;
    }
    return {std::max<std::int64_t>(rows, 0), seconds};
}

}  // namespace

std::int64_t generationsDone(const std::string& folder, int runs)
{
    std::int64_t done = 0;
    for (int r = 0; r < runs; ++r)
        done += generationRows(storage::generationsCsvPath(storage::runFolderPath(folder, r))).first;
    return done;
}

StepRate stepRate(const std::vector<ResolvedJob>& jobs, const std::string& dir)
{
    double steps = 0.0, seconds = 0.0;
    for (const ResolvedJob& j : jobs) {
        if (j.cost.generations == 0) continue;
        const double stepsPerGeneration = static_cast<double>(j.cost.steps) / static_cast<double>(j.cost.generations);
        for (int r = 0; r < j.cost.runs; ++r) {
            const auto [rows, s] =
                generationRows(storage::generationsCsvPath(storage::runFolderPath(jobDir(dir, j.job), r)));
            steps += stepsPerGeneration * static_cast<double>(rows);
            seconds += s;
        }
    }
    if (seconds > 1.0) {
        char origin[160];
        std::snprintf(origin, sizeof origin, "measured: %.0f steps/s per job from the generations already in %s",
                      steps / seconds, dir.c_str());
        return {steps / seconds, origin};
    }
    return {kBenchStepsPerSecond, kBenchOrigin};
}

std::string dryRunText(const Study& study, const std::vector<ResolvedJob>& jobs, const std::string& dir, int parallel,
                       int threadsPerJob)
{
    std::ostringstream out;
    out << "study \"" << study.name << "\": " << jobs.size() << " jobs into " << dir << "\n";
    std::int64_t trials = 0, steps = 0, stepsLeft = 0;
    for (const ResolvedJob& j : jobs) {
        out << "  " << j.job.label << "\n    folder " << j.job.folder << "  experiment " << j.job.experiment;
        if (!j.job.sets.empty()) {
            out << "  sets";
            for (const std::string& s : j.job.sets) out << ' ' << s;
        }
        if (!j.job.forkFrom.empty()) out << "  forks \"" << j.job.forkFrom << "\"";
        out << "\n    runs " << j.cost.runs << "  generations " << j.cost.generations << "  trials " << j.cost.trials
            << "  steps " << j.cost.steps;
        const JobState state = jobState(jobDir(dir, j.job));
        if (state == JobState::Complete) out << "  (complete: kept)";
        if (state == JobState::Started) out << "  (started: resumed)";
        out << "\n    evolve " << joined(j.job.flags) << "\n";
        trials += j.cost.trials;
        steps += j.cost.steps;
        if (state != JobState::Complete) stepsLeft += j.cost.steps;
    }
    const StepRate rate = stepRate(jobs, dir);
    const double perJob = rate.stepsPerSecond * threadsPerJob;
    const double seconds = static_cast<double>(stepsLeft) / (perJob * std::max(1, parallel));
    out << "cost: " << trials << " trials, " << steps << " steps (" << stepsLeft << " left); about "
        << duration(seconds) << " at " << parallel << " jobs of " << threadsPerJob << " thread"
        << (threadsPerJob == 1 ? "" : "s") << " side by side (" << rate.origin << ")\n";
    return out.str();
}

std::string statusText(const Study& study, const std::string& dir)
{
    std::ostringstream out;
    int done = 0, started = 0, left = 0;
    out << "study \"" << study.name << "\" in " << dir << "\n";
    for (const StudyJob& job : study.jobs) {
        const std::string folder = jobDir(dir, job);
        const JobState state = jobState(folder);
        out << "  "
            << (state == JobState::Complete      ? "done     "
                    : state == JobState::Started ? "started  "
                                                 : "not yet  ")
            << job.label << "  (" << job.folder << ")";
        if (state == JobState::Started) {
            try {
                const storage::Manifest m = storage::loadManifest(folder);
                const evolution::ExperimentConfig e = storage::recordedExperimentFromJson(m.experiment, folder);
                const JobCost cost = costOf(e);
                out << "  " << generationsDone(folder, e.runs) << "/" << cost.generations << " generations";
            } catch (const common::Error& e) {
                out << "  (" << e.what() << ")";
            }
        }
        out << "\n";
        (state == JobState::Complete ? done : state == JobState::Started ? started : left) += 1;
    }
    out << done << " done, " << started << " started, " << left << " not started, of " << study.jobs.size() << "\n";
    return out.str();
}

std::vector<std::size_t> jobsOfRank(const std::vector<ResolvedJob>& jobs, int rank, int ranks)
{
    std::vector<int> owner(jobs.size(), 0);
    if (ranks > 1) {
        std::map<std::string, std::size_t> byLabel;
        for (std::size_t i = 0; i < jobs.size(); ++i) byLabel[jobs[i].job.label] = i;
        // A fork and its source form one unit, placed by their joint cost.
        std::vector<std::size_t> root(jobs.size());
        for (std::size_t i = 0; i < jobs.size(); ++i)
            root[i] = jobs[i].job.forkFrom.empty() ? i : root[byLabel.at(jobs[i].job.forkFrom)];
        std::vector<double> unitCost(jobs.size(), 0.0);
        for (std::size_t i = 0; i < jobs.size(); ++i) unitCost[root[i]] += static_cast<double>(jobs[i].cost.steps);
        std::vector<std::size_t> units;
        for (std::size_t i = 0; i < jobs.size(); ++i)
            if (root[i] == i) units.push_back(i);
        std::stable_sort(units.begin(), units.end(),
                         [&](std::size_t a, std::size_t b) { return unitCost[a] > unitCost[b]; });
        std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
        std::vector<int> unitOwner(jobs.size(), 0);
        for (const std::size_t u : units) {
            const auto least = std::min_element(load.begin(), load.end());
            unitOwner[u] = static_cast<int>(least - load.begin());
            *least += unitCost[u];
        }
        for (std::size_t i = 0; i < jobs.size(); ++i) owner[i] = unitOwner[root[i]];
    }
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < jobs.size(); ++i)
        if (owner[i] == rank) mine.push_back(i);
    return mine;
}

int runStudy(const std::vector<ResolvedJob>& jobs, const StudyRunOptions& options)
{
    const std::vector<std::size_t> mine = jobsOfRank(jobs, options.rank, options.ranks);
    std::map<std::string, std::size_t> byLabel;
    for (std::size_t i = 0; i < jobs.size(); ++i) byLabel[jobs[i].job.label] = i;
    storage::createJobSubfolder((fs::path(options.dir) / "logs").string());

    struct Running {
        std::size_t job;
        pid_t pid;
        int log;
        Clock::time_point start;
    };
    std::vector<Running> running;
    std::vector<std::size_t> waiting;  // plan order
    std::vector<std::size_t> failed;
    int complete = 0;
    std::int64_t stepsTotal = 0, stepsDoneBefore = 0;
    std::map<std::size_t, std::int64_t> baseGenerations;  // a job's generations when this session started it
    for (const std::size_t i : mine) {
        stepsTotal += jobs[i].cost.steps;
        if (jobState(jobDir(options.dir, jobs[i].job)) == JobState::Complete) {
            ++complete;
            stepsDoneBefore += jobs[i].cost.steps;
        } else {
            waiting.push_back(i);
        }
    }
    const std::string who = options.ranks > 1 ? "study (rank " + std::to_string(options.rank) + ")" : "study";
    const auto say = [&](const std::string& line) {
        if (options.progress == StudyProgress::Terminal) std::fprintf(options.out, "\r\033[K");
        std::fprintf(options.out, "%s: %s\n", who.c_str(), line.c_str());
        std::fflush(options.out);
    };
    if (complete > 0) say(std::to_string(complete) + " of " + std::to_string(mine.size()) + " jobs complete, kept");

    const Clock::time_point start = Clock::now();
    Clock::time_point lastLine = start;
    std::int64_t stepsThisSession = 0;  // of the jobs that ended in this session
    int stopped = 0;
    bool forwarded = false;
    while (!waiting.empty() || !running.empty()) {
        const int stop = options.stopRequest != nullptr ? options.stopRequest->load() : 0;
        if (stop != 0 && !forwarded) {
            // Each job stops after its generation in progress, as a Ctrl-C to evolve does, and stays resumable.
            stopped = stop;
            forwarded = true;
            for (const Running& r : running) ::kill(-r.pid, SIGINT);
            waiting.clear();
        }
        // Start what may start: a free slot, and a fork's source complete.
        for (auto it = waiting.begin(); it != waiting.end() && static_cast<int>(running.size()) < options.parallel;) {
            const StudyJob& job = jobs[*it].job;
            if (!job.forkFrom.empty()) {
                const std::size_t source = byLabel.at(job.forkFrom);
                if (jobState(jobDir(options.dir, jobs[source].job)) != JobState::Complete) {
                    const bool sourceFailed = std::find(failed.begin(), failed.end(), source) != failed.end();
                    if (sourceFailed) {
                        say("job \"" + job.label + "\" not started: the job it forks, \"" + job.forkFrom +
                            "\", failed");
                        failed.push_back(*it);
                        it = waiting.erase(it);
                    } else {
                        ++it;
                    }
                    continue;
                }
            }
            const std::string dir = jobDir(options.dir, job);
            std::vector<std::string> args;
            const JobState state = jobState(dir);
            makeParents(options.dir, job.folder);
            if (state == JobState::Started) {
                args = {"--resume", dir};
            } else {
                args = job.flags;
                args.insert(args.end(), {"--out", dir});
                if (!job.forkFrom.empty())
                    args.insert(args.end(), {"--fork-from", jobDir(options.dir, jobs[byLabel.at(job.forkFrom)].job)});
            }
            args.insert(args.end(), {"--threads", std::to_string(options.threadsPerJob), "--quiet"});
            args.insert(args.end(), options.runFlags.begin(), options.runFlags.end());
            const std::string log = logPath(options.dir, job);
            const int fd = storage::openJobFile(log, O_WRONLY | O_CREAT | O_APPEND, "write");
            const std::string head = "== evolve " + joined(args) + "\n";
            [[maybe_unused]] const ssize_t written = ::write(fd, head.data(), head.size());
            baseGenerations[*it] = generationsDone(dir, jobs[*it].cost.runs);
            running.push_back({*it, spawn(options.evolve, args, fd), fd, Clock::now()});
            if (options.progress != StudyProgress::Terminal)
                say((state == JobState::Started ? "resuming \"" : "starting \"") + job.label + "\" (log " + log + ")");
            it = waiting.erase(it);
        }
        // Reap what ended.
        for (auto it = running.begin(); it != running.end();) {
            int status = 0;
            const pid_t ended = ::waitpid(it->pid, &status, WNOHANG);
            if (ended != it->pid) {
                ++it;
                continue;
            }
            ::close(it->log);
            const StudyJob& job = jobs[it->job].job;
            const double seconds = std::chrono::duration<double>(Clock::now() - it->start).count();
            if (jobState(jobDir(options.dir, job)) == JobState::Complete) {
                ++complete;
                stepsThisSession += jobs[it->job].cost.steps;
                std::string line = "done \"" + job.label + "\" in " + duration(seconds);
                if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
                    line += " (evolve " + describeStatus(status) + ": see " + logPath(options.dir, job) + ")";
                say(line);
            } else if (stopped != 0) {
                say("stopped \"" + job.label + "\" (resumable)");
            } else {
                failed.push_back(it->job);
                say("FAILED \"" + job.label + "\": evolve " + describeStatus(status) + ": see " +
                    logPath(options.dir, job));
            }
            it = running.erase(it);
        }
        // The progress view: jobs done / running / left, and the ETA from this session's pace.
        const Clock::time_point now = Clock::now();
        const bool lineDue = options.progress == StudyProgress::Terminal
            ? now - lastLine >= std::chrono::milliseconds(500)
            : options.progress == StudyProgress::Lines && now - lastLine >= std::chrono::seconds(60);
        if (lineDue && !running.empty()) {
            lastLine = now;
            double partial = 0.0;  // steps of the running jobs' generations written in this session
            double partialBefore = 0.0;
            for (const Running& r : running) {
                const ResolvedJob& j = jobs[r.job];
                if (j.cost.generations == 0) continue;
                const double perGeneration =
                    static_cast<double>(j.cost.steps) / static_cast<double>(j.cost.generations);
                const std::int64_t done = generationsDone(jobDir(options.dir, j.job), j.cost.runs);
                partial += perGeneration * static_cast<double>(done - baseGenerations[r.job]);
                partialBefore += perGeneration * static_cast<double>(baseGenerations[r.job]);
            }
            const double elapsed = std::chrono::duration<double>(now - start).count();
            const double doneNow = static_cast<double>(stepsThisSession) + partial;
            const double all = static_cast<double>(stepsDoneBefore) + partialBefore + doneNow;
            const double left = static_cast<double>(stepsTotal) - all;
            const double eta = doneNow > 0.0 ? left / (doneNow / elapsed) : -1.0;
            char text[256];
            std::snprintf(text, sizeof text, "%d/%zu done, %zu running, %zu left; %.0f%% of the steps; ETA %s",
                          complete, mine.size(), running.size(), waiting.size(),
                          stepsTotal > 0 ? 100.0 * all / static_cast<double>(stepsTotal) : 100.0,
                          duration(eta).c_str());
            if (options.progress == StudyProgress::Terminal)
                std::fprintf(options.out, "\r\033[K%s: %s", who.c_str(), text);
            else
                std::fprintf(options.out, "%s: %s\n", who.c_str(), text);
            std::fflush(options.out);
        }
        if (!running.empty() || !waiting.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (options.progress == StudyProgress::Terminal) std::fprintf(options.out, "\r\033[K");
    if (stopped != 0) {
        std::fprintf(options.out, "%s: interrupted: continue with `study run --resume %s`\n", who.c_str(),
                     shellWord(options.dir).c_str());
        return 128 + stopped;
    }
    std::fprintf(options.out, "%s: %d of %zu jobs complete%s\n", who.c_str(), complete, mine.size(),
                 failed.empty() ? "" : (", " + std::to_string(failed.size()) + " failed").c_str());
    return failed.empty() ? 0 : 1;
}

void forgetLauncherEnvironment()
{
    std::vector<std::string> names;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string entry(*e);
        const std::string name = entry.substr(0, entry.find('='));
        for (const char* prefix : {"OMPI_", "PMIX_", "PMI_", "SLURM_STEP_", "SLURM_PROCID", "SLURM_NTASKS",
                                   "SLURM_LOCALID", "PRTE_", "HYDRA_", "MPI_LOCALNRANKS", "MPI_LOCALRANKID"})
            if (name.rfind(prefix, 0) == 0) names.push_back(name);
    }
    for (const std::string& name : names) ::unsetenv(name.c_str());
}

}  // namespace study
