// storage/src/retests_csv.cpp: retests-by-generation.csv: rows of the retestAt re-tests, appended a generation.
#include "storage/retests_csv.h"

#include <algorithm>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"

namespace storage {

using namespace evolution;

std::string retestsByGenerationPath(const std::string& runDir) { return runDir + "/retests-by-generation.csv"; }

std::string retestsCsvHeader()
{
    return "stage,stageName,generation,retest,trials,mean,min,worstOf5Mean,meanDistance,meanRightTouches,"
           "meanWrongTouches";
}

std::string retestsCsvRows(const ExperimentConfig& experiment, const GenerationStats& stats)
{
    const std::string stageName = stats.stage >= 0 && stats.stage < static_cast<int>(experiment.stages.size())
        ? experiment.stages[static_cast<std::size_t>(stats.stage)].name
        : std::string();
    std::string text;
    for (const GenerationRetest& retest : stats.retests) {
        const RetestResult& r = retest.result;
        std::string row;
        const auto field = [&row](const std::string& value) {
            if (!row.empty()) row += ',';
            row += value;
        };
        field(std::to_string(stats.stage));
        field(csvField(stageName));
        field(std::to_string(stats.generation));
        field(csvField(r.name));
        field(std::to_string(r.trials));
        for (double v :
             {r.mean, retest.worstTrial, r.worstOf5Mean, r.meanDistance, r.meanRightTouches, r.meanWrongTouches})
            field(formatNumber(v));
        text += row + "\n";
    }
    return text;
}

std::int64_t retestsCsvRowCount(const ExperimentConfig& experiment, const RunState& state)
{
    const auto rowsOf = [&](int stage, int generationsRun) {
        const std::vector<int>& at = experiment.retestAt;
        const auto listed = std::lower_bound(at.begin(), at.end(), generationsRun) - at.begin();
        return static_cast<std::int64_t>(listed) *
            static_cast<std::int64_t>(experiment.stages[static_cast<std::size_t>(stage)].retests.size());
    };
    std::int64_t rows = 0;
    for (const StageResult& result : state.finished) rows += rowsOf(result.stage, result.generations);
    if (!state.done(experiment)) rows += rowsOf(state.stage, state.generation);
    return rows;
}

std::size_t retestsCsvPrefix(const std::string& text, std::int64_t rows, const std::string& source)
{
    const std::string header = retestsCsvHeader() + "\n";
    if (text.compare(0, header.size(), header) != 0) {
        const std::string line = text.substr(0, std::min(text.find('\n'), std::size_t{200}));
        throw common::Error(source + ": the first line is not the retests-by-generation.csv header, got '" + line +
                            "' (rows could not be appended to it)");
    }
    std::size_t end = header.size();
    std::int64_t complete = 0;
    bool quoted = false;
    for (std::size_t i = header.size(); i < text.size() && complete < rows; ++i) {
        if (text[i] == '"') {
            quoted = !quoted;
        } else if (text[i] == '\n' && !quoted) {
            ++complete;
            end = i + 1;
        }
    }
    if (complete < rows)
        throw common::Error(source + ": holds " + std::to_string(complete) + " complete rows, expected at least " +
                            std::to_string(rows));
    return end;
}

RetestsCsvReporter::RetestsCsvReporter(const ExperimentConfig& experiment, std::string path)
    : m_experiment(experiment), m_path(std::move(path))
{}

void RetestsCsvReporter::open(const RunState& state)
{
    if (m_experiment.retestAt.empty()) return;
    if (state.completedGenerations == 0) {
        const std::string header = retestsCsvHeader() + "\n";
        writeFileAtomic(m_path, header);
        m_file = AppendFile(m_path, header.size());
        return;
    }
    // A few rows per listed generation: read whole, once per resume.
    const std::string text = readFile(m_path, kMaxReadBytes, PathOrigin::JobFolder);
    std::size_t keep = 0;
    try {
        keep = retestsCsvPrefix(text, retestsCsvRowCount(m_experiment, state), m_path);
    } catch (const common::Error& e) {
        throw common::Error(std::string(e.what()) +
                            " (the re-tests its run's checkpoint records); the run cannot be continued");
    }
    m_file = AppendFile(m_path, keep);
}

void RetestsCsvReporter::onGenerationStart(const RunState& state)
{
    if (!m_file.isOpen()) open(state);
}

void RetestsCsvReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)state;
    if (!m_file.isOpen() || stats.retests.empty()) return;
    m_file.append(retestsCsvRows(m_experiment, stats));
}

}  // namespace storage
