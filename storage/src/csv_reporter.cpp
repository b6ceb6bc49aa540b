// storage/src/csv_reporter.cpp: the generations.csv writer.
#include "storage/csv_reporter.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "storage/atomic_file.h"

namespace storage {

using namespace evolution;

std::string formatNumber(double value)
{
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.12g", value);
    return buffer;
}

std::string generationsCsvHeader()
{
    return "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
           "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds";
}

std::string generationsCsvRow(const ExperimentConfig& experiment, const GenerationStats& stats)
{
    std::string connections;
    for (double c : stats.meanConnections) {
        if (!connections.empty()) connections += ';';
        connections += formatNumber(c);
    }
    const std::string stageName = stats.stage >= 0 && stats.stage < static_cast<int>(experiment.stages.size())
                                      ? experiment.stages[static_cast<std::size_t>(stats.stage)].name
                                      : std::string();
    // Appended field by field: GCC 12 warns (-Wrestrict, a false positive) on "literal" + temporary string.
    std::string row;
    const auto field = [&row](const std::string& text) {
        if (!row.empty()) row += ',';
        row += text;
    };
    field(std::to_string(stats.run));
    field(std::to_string(stats.stage));
    field(stageName);
    field(std::to_string(stats.generation));
    for (double v : {stats.best, stats.mean, stats.median, stats.worst, stats.bestMeanDistance, stats.bestRightTouches,
                     stats.bestWrongTouches, stats.bestCollisions})
        field(formatNumber(v));
    field(std::to_string(stats.nonFinite));
    field(connections);
    field(std::to_string(stats.evaluations));
    field(formatNumber(stats.seconds));
    return row;
}

std::string generationsCsv(const ExperimentConfig& experiment, const std::vector<GenerationStats>& history)
{
    std::string text = generationsCsvHeader() + "\n";
    for (const GenerationStats& stats : history) text += generationsCsvRow(experiment, stats) + "\n";
    return text;
}

CsvReporter::CsvReporter(const ExperimentConfig& experiment, std::string path)
    : m_experiment(experiment), m_path(std::move(path))
{
}

void CsvReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)stats;
    write(state);
}

void CsvReporter::write(const RunState& state) const
{
    writeFileAtomic(m_path, generationsCsv(m_experiment, state.history));
}

} // namespace storage
