// evolution/src/evaluator.cpp: serial and thread-pool evaluators over (genome, trial) work items.
#include "evolution/evaluator.h"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "evolution/trial_score.h"

namespace evolution {

namespace {

controller::Controller buildController(const EvaluationBatch& batch, int genomeIndex)
{
    return controller::Controller::build(*batch.layout, (*batch.genomes)[static_cast<std::size_t>(genomeIndex)],
                                         batch.plasticity, batch.lesioned);
}

void aggregateAll(const EvaluationBatch& batch, std::vector<Evaluation>& out)
{
    for (Evaluation& evaluation : out) evaluation.fitness = aggregate(evaluation.trials, batch.aggregation);
}

void prepare(const EvaluationBatch& batch, std::vector<Evaluation>& out)
{
    out.assign(batch.genomes->size(), Evaluation{});
    for (Evaluation& evaluation : out) evaluation.trials.resize(batch.trialSeeds.size());
}

class SerialEvaluator final : public Evaluator {
public:
    void evaluate(const EvaluationBatch& batch, std::vector<Evaluation>& out) override
    {
        out.clear();
        for (int g = 0; g < static_cast<int>(batch.genomes->size()); ++g) out.push_back(evaluateGenome(batch, g));
    }
    int concurrency() const override { return 1; }
};

// Workers stay alive between batches; each batch is split into (genome, trial) items taken from an
// atomic counter. Every item writes only its own slot, so the result does not depend on the schedule.
class ThreadPoolEvaluator final : public Evaluator {
public:
    explicit ThreadPoolEvaluator(int threads)
    {
        for (int i = 1; i < threads; ++i) m_workers.emplace_back([this] { workerLoop(); });
    }

    ~ThreadPoolEvaluator() override
    {
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_stopping = true;
        }
        m_wake.notify_all();
        for (std::thread& worker : m_workers) worker.join();
    }

    void evaluate(const EvaluationBatch& batch, std::vector<Evaluation>& out) override
    {
        prepare(batch, out);
        const int trials = static_cast<int>(batch.trialSeeds.size());
        const int items = static_cast<int>(batch.genomes->size()) * trials;
        // Decoded once per genome, up front: microseconds each, against a trial's hundreds.
        std::vector<controller::Controller> controllers;
        controllers.reserve(batch.genomes->size());
        for (int g = 0; g < static_cast<int>(batch.genomes->size()); ++g)
            controllers.push_back(buildController(batch, g));

        m_job = [&](int item) {
            const int g = item / trials;
            const int t = item % trials;
            out[static_cast<std::size_t>(g)].trials[static_cast<std::size_t>(t)] = runTrial(
                controllers[static_cast<std::size_t>(g)], batch.context, batch.trialSeeds[static_cast<std::size_t>(t)]);
        };
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_items = items;
            m_next.store(0);
            m_active = static_cast<int>(m_workers.size());
            m_error = nullptr;
            ++m_batch;
        }
        m_wake.notify_all();
        work();
        {
            std::unique_lock<std::mutex> lock(m_mutex);
            m_done.wait(lock, [this] { return m_active == 0; });
        }
        m_job = nullptr;
        if (m_error) std::rethrow_exception(m_error);
        aggregateAll(batch, out);
    }

    int concurrency() const override { return static_cast<int>(m_workers.size()) + 1; }

private:
    void work()
    {
        for (;;) {
            const int item = m_next.fetch_add(1);
            if (item >= m_items) return;
            try {
                m_job(item);
            } catch (...) {
                std::lock_guard<std::mutex> lock(m_mutex);
                if (!m_error) m_error = std::current_exception();
                m_next.store(m_items);
            }
        }
    }

    void workerLoop()
    {
        std::uint64_t seen = 0;
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(m_mutex);
                m_wake.wait(lock, [&] { return m_stopping || m_batch != seen; });
                if (m_stopping) return;
                seen = m_batch;
            }
            work();
            {
                std::lock_guard<std::mutex> lock(m_mutex);
                --m_active;
            }
            m_done.notify_one();
        }
    }

    std::vector<std::thread> m_workers;
    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::condition_variable m_done;
    std::function<void(int)> m_job;
    std::atomic<int> m_next{0};
    int m_items = 0;
    int m_active = 0;
    std::uint64_t m_batch = 0;
    bool m_stopping = false;
    std::exception_ptr m_error;
};

}  // namespace

Evaluation evaluateGenome(const EvaluationBatch& batch, int genomeIndex)
{
    const controller::Controller ctrl = buildController(batch, genomeIndex);
    Evaluation evaluation;
    evaluation.trials.reserve(batch.trialSeeds.size());
    for (std::uint64_t seed : batch.trialSeeds) evaluation.trials.push_back(runTrial(ctrl, batch.context, seed));
    evaluation.fitness = aggregate(evaluation.trials, batch.aggregation);
    return evaluation;
}

std::unique_ptr<Evaluator> makeSerialEvaluator() { return std::make_unique<SerialEvaluator>(); }

std::unique_ptr<Evaluator> makeThreadPoolEvaluator(int threads)
{
    if (threads <= 1) return makeSerialEvaluator();
    return std::make_unique<ThreadPoolEvaluator>(threads);
}

}  // namespace evolution
