// storage/src/generations_csv.cpp: the generations.csv writer and reader.
#include "storage/generations_csv.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "storage/csv.h"

namespace storage {

using namespace evolution;

namespace {

int parseInt(const std::string& text, const std::string& where)
{
    const double value = parseNumber(text, where);
    if (!(value == std::floor(value)) || std::fabs(value) > 1e9) throw common::Error(where + ": expected an integer, got '" + text + "'");
    return static_cast<int>(value);
}

// The ";"-joined list of mean_connections ("" is no value, "a;" two values, the second empty).
std::vector<std::string> splitOnSemicolons(const std::string& text)
{
    std::vector<std::string> parts;
    if (text.empty()) return parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t end = text.find(';', start);
        parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) return parts;
        start = end + 1;
    }
}

} // namespace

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
    field(csvField(stageName));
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

std::size_t generationsCsvPrefix(const std::string& text, std::int64_t rows, const std::string& source)
{
    const std::string header = generationsCsvHeader() + "\n";
    if (text.compare(0, header.size(), header) != 0) {
        const std::string first = text.substr(0, std::min(text.find('\n'), std::size_t{200}));
        throw common::Error(source + ": the first line is not this version's generations.csv header, got '" + first +
                            "' (rows could not be appended to it)");
    }
    // Rows end at a line break outside quotes; a doubled quote inside a quoted field toggles twice.
    std::size_t end = header.size();
    std::int64_t complete = 0;
    bool quoted = false;
    for (std::size_t i = end; i < text.size() && complete < rows; ++i) {
        if (text[i] == '"') quoted = !quoted;
        else if (text[i] == '\n' && !quoted) {
            ++complete;
            end = i + 1;
        }
    }
    if (complete < rows) {
        throw common::Error(source + ": holds " + std::to_string(complete) + " complete rows, expected at least " +
                            std::to_string(rows));
    }
    return end;
}

std::vector<GenerationRow> parseGenerationsCsv(const std::string& text, const std::string& source)
{
    const std::vector<CsvRecord> records = readCsvRecords(text, source);
    if (records.empty()) throw common::Error(source + ": empty file, expected a generations.csv header");
    const std::vector<std::string>& header = records.front().fields;
    std::map<std::string, std::size_t> column;
    for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
    for (const char* name : {"run", "stage", "generation", "best", "mean", "worst", "mean_connections"})
        if (!column.count(name)) throw common::Error(source + ": header has no column '" + name + "'");
    const auto nameColumn = column.find("stage_name");
    std::vector<GenerationRow> rows;
    for (std::size_t r = 1; r < records.size(); ++r) {
        const std::vector<std::string>& cells = records[r].fields;
        const std::string where = source + ":" + std::to_string(records[r].line);
        if (cells.size() != header.size())
            throw common::Error(where + ": expected " + std::to_string(header.size()) + " fields, got " +
                                std::to_string(cells.size()));
        GenerationRow row;
        row.run = parseInt(cells[column["run"]], where + " run");
        row.stage = parseInt(cells[column["stage"]], where + " stage");
        if (nameColumn != column.end()) row.stageName = cells[nameColumn->second];
        row.generation = parseInt(cells[column["generation"]], where + " generation");
        row.best = parseNumber(cells[column["best"]], where + " best");
        row.mean = parseNumber(cells[column["mean"]], where + " mean");
        row.worst = parseNumber(cells[column["worst"]], where + " worst");
        for (const std::string& c : splitOnSemicolons(cells[column["mean_connections"]]))
            row.meanConnections.push_back(parseNumber(c, where + " mean_connections"));
        rows.push_back(std::move(row));
    }
    return rows;
}

} // namespace storage
