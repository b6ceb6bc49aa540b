// evolution/src/job.cpp: scheduling the runs of a job over threads; each run's files come from reporters.
#include "evolution/job.h"

#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "evolution/checkpoint_reporter.h"
#include "evolution/csv_reporter.h"
#include "evolution/json_io.h"
#include "evolution/output_folder.h"

namespace evolution {

namespace fs = std::filesystem;

namespace {

// What the workers share: the stop hook's counter, the first error, and the stop flag it raises.
class JobControl {
public:
    explicit JobControl(int stopAfter) : m_stopAfter(stopAfter) {}

    /// Claims one generation; false once the job must stop.
    bool claimGeneration()
    {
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

    bool stopped() const { return m_stopped.load(); }

private:
    int m_stopAfter = 0;
    std::atomic<int> m_claimed{0};
    std::atomic<bool> m_stopped{false};
    std::mutex m_mutex;
    std::exception_ptr m_error;
};

// One run to its end (or until the job stops), with its own file reporters.
void runOne(const ExperimentConfig& recorded, const std::string& dir, RunState& state, Evaluator& evaluator, const JobOptions& options, JobControl& control)
{
    const std::string runDir = runFolderPath(dir, state.run);
    std::error_code ec;
    fs::create_directories(runDir, ec);
    if (ec) throw common::Error("cannot create " + runDir + ": " + ec.message());
    CsvReporter csv(recorded, generationsCsvPath(runDir));
    RunFolderReporter files(recorded, runDir);
    CheckpointReporter checkpoint(recorded, checkpointPath(runDir));
    ReporterList reporters;
    reporters.add(&csv);
    reporters.add(&files);
    reporters.add(&checkpoint);  // last of the files: a checkpoint never runs ahead of what it describes
    if (options.progress) reporters.add(options.progress);
    while (!state.done(recorded) && control.claimGeneration()) stepRun(recorded, state, evaluator, reporters);
}

} // namespace

std::vector<RunState> loadOrStartRuns(const ExperimentConfig& recorded, const std::vector<BaseLayer>& baseLayers,
                                      const std::string& dir)
{
    std::vector<RunState> states;
    for (int r = 0; r < recorded.runs; ++r) {
        const std::string path = checkpointPath(runFolderPath(dir, r));
        std::error_code ec;
        if (fs::exists(path, ec)) {
            RunState state = loadCheckpoint(path, recorded);
            if (state.run != r) throw common::Error(path + ": holds run " + std::to_string(state.run) + ", expected " + std::to_string(r));
            states.push_back(std::move(state));
        } else {
            states.push_back(startRunWithBaseLayers(recorded, r, baseLayers));
        }
    }
    return states;
}

bool runJob(const ExperimentConfig& recorded, const std::string& dir, std::vector<RunState>& states,
            const JobOptions& options)
{
    std::vector<RunState*> pending;
    for (RunState& state : states)
        if (!state.done(recorded)) pending.push_back(&state);
    const int threads = std::max(1, options.threads);
    JobControl control(options.stopAfterGenerations);

    if (options.evaluator) {
        for (RunState* state : pending) {
            if (control.stopped()) break;
            try {
                runOne(recorded, dir, *state, *options.evaluator, options, control);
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
                        runOne(recorded, dir, *pending[i], *evaluator, options, control);
                    } catch (...) {
                        control.fail(std::current_exception());
                    }
                }
            });
        }
        for (std::thread& worker : workers) worker.join();
    } else {
        const std::unique_ptr<Evaluator> evaluator = threads > 1 ? makeThreadPoolEvaluator(threads) : makeSerialEvaluator();
        for (RunState* state : pending) {
            if (control.stopped()) break;
            try {
                runOne(recorded, dir, *state, *evaluator, options, control);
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

} // namespace evolution
