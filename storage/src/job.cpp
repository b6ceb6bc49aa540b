// storage/src/job.cpp: scheduling the runs of a job over threads; each run's files come from reporters.
#include "storage/job.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "controller/layered_controller.h"
#include "evolution/stage_plan.h"
#include "storage/atomic_file.h"
#include "storage/checkpoint_file.h"
#include "storage/checkpoint_reporter.h"
#include "storage/controller_file.h"
#include "storage/csv_reporter.h"
#include "storage/experiment_file.h"
#include "storage/folders.h"
#include "storage/generations_csv.h"
#include "storage/output_folder.h"
#include "storage/retests_csv.h"

namespace storage {

using namespace evolution;

namespace fs = std::filesystem;

namespace {

// What the workers share: the stop hook's counter, the first error, and the stop flag it raises.
class JobControl {
public:
    JobControl(int stopAfter, const std::atomic<int>* stopRequest) : m_stopAfter(stopAfter), m_stopRequest(stopRequest)
    {}

    /// Claims one generation; false once the job must stop.
    bool claimGeneration()
    {
        if (m_stopRequest && m_stopRequest->load() != 0) m_stopped = true;
        if (m_stopped.load()) return false;
        if (m_stopAfter > 0 && m_claimed.fetch_add(1) >= m_stopAfter) {
            m_stopped = true;
            return false;
        }
        return true;
    }

    void fail(std::exception_ptr error)
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        if (!m_error) m_error = error;
        m_stopped = true;
    }

    void rethrow()
    {
        if (m_error) std::rethrow_exception(m_error);
    }

    bool stopped() const { return m_stopped.load() || (m_stopRequest && m_stopRequest->load() != 0); }

private:
    int m_stopAfter = 0;
    const std::atomic<int>* m_stopRequest = nullptr;
    std::atomic<int> m_claimed{0};
    std::atomic<bool> m_stopped{false};
    std::mutex m_mutex;
    std::exception_ptr m_error;
};

// One run to its end (or until the job stops), with its own file reporters.
void runOne(const ExperimentConfig& recorded, const std::string& dir, RunState& state, Evaluator& evaluator,
            const JobOptions& options, JobControl& control, int csvVersion)
{
    const std::string runDir = runFolderPath(dir, state.run);
    createJobSubfolder(runDir);
    CsvReporter csv(recorded, generationsCsvPath(runDir), csvVersion);
    RetestsCsvReporter retests(recorded, retestsByGenerationPath(runDir));
    RunFolderReporter files(recorded, runDir);
    CheckpointReporter checkpoint(recorded, checkpointPath(runDir));
    ReporterList reporters;
    reporters.add(&csv);
    reporters.add(&retests);
    reporters.add(&files);
    reporters.add(&checkpoint);  // last of the files: a checkpoint never runs ahead of what it describes
    if (options.progress) reporters.add(options.progress);
    const std::vector<StagePlan> plans = planStages(recorded);
    while (!state.done(recorded) && control.claimGeneration()) stepRun(recorded, plans, state, evaluator, reporters);
    // A run whose every stage was skipped (nothing to evolve, see stepRun) saw no generation, so no reporter wrote
    // its generations.csv (a header alone) or its checkpoint: written here, it is a finished run like any other.
    if (state.done(recorded) && state.completedGenerations == 0) {
        csv.open(state);
        retests.open(state);
        saveCheckpoint(checkpointPath(runDir), state, recorded);
    }
}

}  // namespace

std::vector<RunState> loadOrStartRuns(const ExperimentConfig& recorded, const std::vector<BaseLayer>& baseLayers,
                                      const std::string& dir)
{
    std::vector<RunState> states;
    for (int r = 0; r < recorded.runs; ++r) {
        const std::string runDir = runFolderPath(dir, r);
        const std::string path = checkpointPath(runDir);
        std::error_code ec;
        // Nothing is read through a link: a run folder or checkpoint that is one is refused by name, not followed
        // (and a dangling one is not taken for a run that never started).
        if (fs::is_symlink(fs::symlink_status(runDir, ec)))
            throw common::Error(runDir + " is a symbolic link, not a folder: remove it");
        if (fs::exists(fs::symlink_status(path, ec))) {
            RunState state = loadCheckpoint(path, recorded);
            if (state.run != r)
                throw common::Error(path + ": holds run " + std::to_string(state.run) + ", expected " +
                                    std::to_string(r));
            // The checksum only says the file is whole: an edited checkpoint with a recomputed checksum passes it.
            if (state.seed != evolution::runSeed(recorded.seed, r))
                throw common::Error(path + ": state.seed = " + std::to_string(state.seed) + ": expected " +
                                    std::to_string(evolution::runSeed(recorded.seed, r)) + ", run " +
                                    std::to_string(r) + "'s seed from the experiment's seed " +
                                    std::to_string(recorded.seed) + " in manifest.json");
            // With base layers the first stage starts from a population built before its first generation.
            if (!baseLayers.empty() && state.stage == 0 && state.population.empty())
                throw common::Error(path + ": state.population: expected " + std::to_string(recorded.ga.population) +
                                    " genomes (the job has base layers), got none");
            states.push_back(std::move(state));
        } else {
            states.push_back(startRunWithBaseLayers(recorded, r, baseLayers));
        }
    }
    return states;
}

namespace {

/// toJson without layoutOptions.conditionalReading (SPEC A5): the reading changes only the stages whose layout has an
/// input that takes a higher layer's output, which sharedStages compares by their layouts instead, so a raw job's
/// earlier stages can seed a binary one.
nlohmann::json withoutReading(const ExperimentConfig& experiment)
{
    nlohmann::json document = toJson(experiment);
    document["layoutOptions"].erase("conditionalReading");
    return document;
}

bool sameLayout(const ExperimentConfig& source, const ExperimentConfig& target, int stage)
{
    return evolution::planStage(source, stage).layout == evolution::planStage(target, stage).layout;
}

}  // namespace

int sharedStages(const ExperimentConfig& source, const ExperimentConfig& target)
{
    const nlohmann::json a = withoutReading(source);
    const nlohmann::json b = withoutReading(target);
    // retestAt too: the taken-over stages' retests-by-generation.csv rows are the source's.
    for (const char* key : {"seed", "runs", "ga", "world", "plasticity", "layoutOptions", "retestAt"})
        if (a.value(key, nlohmann::json()) != b.value(key, nlohmann::json())) return 0;
    int shared = 0;
    while (shared < static_cast<int>(a["stages"].size()) && shared < static_cast<int>(b["stages"].size()) &&
           a["stages"][static_cast<std::size_t>(shared)] == b["stages"][static_cast<std::size_t>(shared)] &&
           sameLayout(source, target, shared))
        ++shared;
    return shared;
}

namespace {

// The first key path where `a` and `b` differ, depth first, with both values ("" if equal).
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path)
{
    if (a == b) return "";
    const auto child = [&path](const std::string& key) { return path.empty() ? key : path + "." + key; };
    if (a.is_object() && b.is_object()) {
        for (auto it = a.begin(); it != a.end(); ++it) {
            if (!b.contains(it.key())) return child(it.key()) + " (only in the source)";
            const std::string d = firstDifference(it.value(), b[it.key()], child(it.key()));
            if (!d.empty()) return d;
        }
        for (auto it = b.begin(); it != b.end(); ++it)
            if (!a.contains(it.key())) return child(it.key()) + " (only in the new experiment)";
    }
    if (a.is_array() && b.is_array() && a.size() == b.size()) {
        for (std::size_t i = 0; i < a.size(); ++i) {
            const std::string d = firstDifference(a[i], b[i], child(std::to_string(i)));
            if (!d.empty()) return d;
        }
    }
    return path + " (" + a.dump() + " in the source, " + b.dump() + " here)";
}

}  // namespace

std::vector<RunState> forkStates(const ExperimentConfig& source, const std::string& sourceDir,
                                 const ExperimentConfig& target, int stages)
{
    const std::string what = "--fork-from " + sourceDir + ": ";
    const int shared = sharedStages(source, target);
    const int limit = std::min(shared, static_cast<int>(target.stages.size()) - 1);
    if (shared == 0) {
        const nlohmann::json a = withoutReading(source), b = withoutReading(target);
        std::string difference;
        for (const char* key : {"seed", "runs", "ga", "world", "plasticity", "layoutOptions", "retestAt"})
            if (difference.empty())
                difference = firstDifference(a.value(key, nlohmann::json()), b.value(key, nlohmann::json()), key);
        if (difference.empty()) difference = firstDifference(a["stages"][0], b["stages"][0], "stages.0");
        if (difference.empty())
            difference = std::string("layoutOptions.conditionalReading (\"") +
                controller::toString(source.layoutOptions.conditionalReading) + "\" in the source, \"" +
                controller::toString(target.layoutOptions.conditionalReading) +
                "\" here), which changes stage 0's layout";
        throw common::Error(what + "nothing to take over: the experiments differ at " + difference +
                            "; a fork takes over the leading stages of a job with the same seed, runs, ga, world, "
                            "plasticity, layoutOptions and retestAt, up to the first stage that differs (the "
                            "conditional reading only where it changes a stage's layout)");
    }
    if (limit == 0)
        throw common::Error(what + "nothing to take over: the new experiment has " +
                            std::to_string(target.stages.size()) +
                            " stage(s), all of them the source's, and a fork leaves at least its last stage to run");
    if (stages < 1 || stages > limit)
        throw common::Error(what + "--fork-stages " + std::to_string(stages) + ": expected 1.." +
                            std::to_string(limit) + " (the experiments share " + std::to_string(shared) +
                            " stage(s), and a fork leaves at least the new experiment's last stage to run)");
    std::vector<RunState> states;
    for (int r = 0; r < target.runs; ++r) {
        const std::string path = checkpointPath(runFolderPath(sourceDir, r));
        const RunState finished = loadCheckpoint(path, source);
        if (finished.run != r || static_cast<int>(finished.finished.size()) < stages)
            throw common::Error(path + ": run " + std::to_string(finished.run) + " has finished " +
                                std::to_string(finished.finished.size()) + " stage(s), expected run " +
                                std::to_string(r) + " with at least " + std::to_string(stages));
        RunState state;
        state.run = r;
        state.seed = finished.seed;
        state.stage = stages;
        state.generation = 0;
        state.finished.assign(finished.finished.begin(), finished.finished.begin() + stages);
        for (const StageResult& result : state.finished) state.completedGenerations += result.generations;
        // Each generation evaluates ga.population genomes on ga.trials trials, and the two experiments share ga.
        state.evaluations = state.completedGenerations * target.ga.population * target.ga.trials;
        // The taken-over stages' rows must be there before anything is written (writeForkedRuns copies them).
        const std::string sourceCsv = generationsCsvPath(runFolderPath(sourceDir, r));
        generationsCsvPrefix(readFile(sourceCsv, kMaxReadBytes, PathOrigin::JobFolder), state.completedGenerations,
                             sourceCsv);
        if (!target.retestAt.empty()) {
            const std::string sourceRetests = retestsByGenerationPath(runFolderPath(sourceDir, r));
            retestsCsvPrefix(readFile(sourceRetests, kMaxReadBytes, PathOrigin::JobFolder),
                             retestsCsvRowCount(target, state), sourceRetests);
        }
        states.push_back(std::move(state));
    }
    return states;
}

void writeForkedRuns(const ExperimentConfig& target, const std::vector<RunState>& states, const std::string& sourceDir,
                     const std::string& dir)
{
    for (const RunState& state : states) {
        // The files the taken-over stages would have written.
        const std::string runDir = runFolderPath(dir, state.run);
        createJobSubfolder(runDir);
        for (const StageResult& result : state.finished)
            saveController(stageBestPath(runDir, result.stage), stageControllerFile(target, result));
        // The taken-over stages' rows, as the source wrote them (the shared stages have the same names).
        const std::string sourceCsv = generationsCsvPath(runFolderPath(sourceDir, state.run));
        const std::string rows = readFile(sourceCsv, kMaxReadBytes, PathOrigin::JobFolder);
        writeFileAtomic(generationsCsvPath(runDir),
                        rows.substr(0, generationsCsvPrefix(rows, state.completedGenerations, sourceCsv)));
        if (!target.retestAt.empty()) {
            const std::string sourceRetests = retestsByGenerationPath(runFolderPath(sourceDir, state.run));
            const std::string retests = readFile(sourceRetests, kMaxReadBytes, PathOrigin::JobFolder);
            writeFileAtomic(
                retestsByGenerationPath(runDir),
                retests.substr(0, retestsCsvPrefix(retests, retestsCsvRowCount(target, state), sourceRetests)));
        }
        saveCheckpoint(checkpointPath(runDir), state, target);  // so the job starts (and resumes) from here
    }
}

void checkForkTarget(const std::string& sourceDir, const std::string& outDir)
{
    std::error_code ec;
    // Resolved through links and `.`/`..` as far as the paths exist, so every spelling of one folder compares equal.
    const fs::path source = fs::weakly_canonical(fs::absolute(sourceDir, ec), ec).lexically_normal();
    const fs::path out = fs::weakly_canonical(fs::absolute(outDir, ec), ec).lexically_normal();
    const auto trimmed = [](const fs::path& p) { return p.has_filename() ? p : p.parent_path(); };
    const fs::path s = trimmed(source), o = trimmed(out);
    const std::string flags = "--fork-from " + sourceDir + " and --out " + outDir;
    if (s == o || fs::equivalent(sourceDir, outDir, ec))
        throw common::Error(flags +
                            " are the same folder: a fork writes a new job and reads the source's runs as it "
                            "goes (with --force the source would be removed first); choose another --out");
    if (std::mismatch(o.begin(), o.end(), s.begin(), s.end()).first == o.end())
        throw common::Error("--out " + outDir + " holds the --fork-from folder " + sourceDir +
                            " (its run folders are the kind --force removes); choose an --out outside it");
}

std::vector<RunState> forkRuns(const ExperimentConfig& source, const std::string& sourceDir,
                               const ExperimentConfig& target, int stages, const std::string& dir)
{
    std::vector<RunState> states = forkStates(source, sourceDir, target, stages);
    writeForkedRuns(target, states, sourceDir, dir);
    return states;
}

bool runJob(const ExperimentConfig& recorded, const std::string& dir, std::vector<RunState>& states,
            const JobOptions& options)
{
    std::vector<RunState*> pending;
    for (RunState& state : states)
        if (!state.done(recorded)) pending.push_back(&state);
    const int threads = std::max(1, options.threads);
    JobControl control(options.stopAfterGenerations, options.stopRequest);
    // A job begun with version 1 of generations.csv keeps it in the runs it starts now, so its runs stay alike.
    const int csvVersion = generationsCsvJobVersion(dir, recorded.runs);

    if (options.evaluator) {
        for (RunState* state : pending) {
            if (control.stopped()) break;
            try {
                runOne(recorded, dir, *state, *options.evaluator, options, control, csvVersion);
            } catch (...) {
                control.fail(std::current_exception());
            }
        }
    } else if (threads > 1 && static_cast<int>(pending.size()) >= threads) {
        // Side by side: each worker takes the next pending run and evaluates it serially.
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> workers;
        for (int w = 0; w < threads; ++w) {
            workers.emplace_back([&] {
                const std::unique_ptr<Evaluator> evaluator = makeSerialEvaluator();
                for (std::size_t i = next++; i < pending.size() && !control.stopped(); i = next++) {
                    try {
                        runOne(recorded, dir, *pending[i], *evaluator, options, control, csvVersion);
                    } catch (...) {
                        control.fail(std::current_exception());
                    }
                }
            });
        }
        for (std::thread& worker : workers) worker.join();
    } else {
        const std::unique_ptr<Evaluator> evaluator =
            threads > 1 ? makeThreadPoolEvaluator(threads) : makeSerialEvaluator();
        for (RunState* state : pending) {
            if (control.stopped()) break;
            try {
                runOne(recorded, dir, *state, *evaluator, options, control, csvVersion);
            } catch (...) {
                control.fail(std::current_exception());
            }
        }
    }
    control.rethrow();
    for (const RunState& state : states)
        if (!state.done(recorded)) return false;
    return true;
}

}  // namespace storage
