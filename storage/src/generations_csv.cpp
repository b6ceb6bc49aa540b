// storage/src/generations_csv.cpp: the generations.csv writer and reader.
#include "storage/generations_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include <fcntl.h>
#include <unistd.h>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/output_folder.h"

namespace storage {

using namespace evolution;

namespace {

// The largest run, stage and generation index a job can write (runs <= 100000, stages <= 1000, generations
// <= 10^6 a stage), so what a reader sizes or draws from them stays in the job's bounds.
constexpr int kMaxRunIndex = 99999;
constexpr int kMaxStageIndex = 999;
constexpr int kMaxGenerationIndex = 999999;
constexpr int kMaxCount = 100000;  // a census count: at most a population (ga.population <= 100000)

// An index 0..max: checked before the cast (a double out of int's range converts to undefined behaviour).
int parseIndex(const std::string& text, const std::string& where, int max)
{
    const double value = parseNumber(text, where);
    if (!(value == std::floor(value))) throw common::Error(where + ": expected an integer, got '" + text + "'");
    if (!(value >= 0.0 && value <= max))
        throw common::Error(where + ": expected 0.." + std::to_string(max) + ", got '" + text + "'");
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

}  // namespace

std::string generationsCsvHeader(int version)
{
    // The census goes before seconds, so the one timing column stays the last (what comparisons of two jobs mask).
    const std::string head = "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,"
                             "best_right_touches,best_wrong_touches,best_collisions,non_finite,mean_connections,"
                             "evaluations,";
    return head + (version == 1 ? "seconds" : "absent_equivalent,new_layer_drive_share,touch_nothing,seconds");
}

int generationsCsvHeaderVersion(const std::string& line)
{
    for (int version = 1; version <= kGenerationsCsvVersion; ++version)
        if (line == generationsCsvHeader(version)) return version;
    return 0;
}

std::string generationsCsvRow(const ExperimentConfig& experiment, const GenerationStats& stats, int version)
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
    if (version >= 2) {
        // Empty, not a number, when not measured: a stage with no frozen layers, or no layer that drives.
        const auto count = [](int n) { return n < 0 ? std::string() : std::to_string(n); };
        field(count(stats.absentEquivalent));
        field(std::isnan(stats.newLayerDriveShare) ? std::string() : formatNumber(stats.newLayerDriveShare));
        field(count(stats.touchNothing));
    }
    field(formatNumber(stats.seconds));
    return row;
}

std::string generationsCsv(const ExperimentConfig& experiment, const std::vector<GenerationStats>& history, int version)
{
    std::string text = generationsCsvHeader(version) + "\n";
    for (const GenerationStats& stats : history) text += generationsCsvRow(experiment, stats, version) + "\n";
    return text;
}

namespace {

/// Finds where the first `wanted` rows after the header end, as the text arrives in pieces: a row ends at a line
/// break outside quotes (a doubled quote inside a quoted field toggles twice).
class RowEnds {
public:
    explicit RowEnds(std::int64_t wanted) : m_wanted(wanted) {}

    /// Takes the next `size` bytes (the first piece starts with the header); true once the rows are complete.
    bool feed(const char* data, std::size_t size, const std::string& source)
    {
        std::size_t i = 0;
        if (m_version == 0) {
            // The header line, possibly over several pieces, recognised once its line break arrives.
            for (; i < size && data[i] != '\n'; ++i) m_first += data[i];
            if (m_first.size() > kLongestHeader) failHeader(source);
            if (i == size) {
                m_offset += size;
                return false;
            }
            m_version = generationsCsvHeaderVersion(m_first);
            if (m_version == 0) failHeader(source);
            ++i;
            m_end = m_offset + i;
        }
        for (; i < size && m_complete < m_wanted; ++i) {
            if (data[i] == '"')
                m_quoted = !m_quoted;
            else if (data[i] == '\n' && !m_quoted) {
                ++m_complete;
                m_end = m_offset + i + 1;
            }
        }
        m_offset += size;
        return done();
    }

    bool done() const { return m_version != 0 && m_complete >= m_wanted; }

    /// After the last piece: the prefix's length, or common::Error naming `source`.
    std::size_t end(const std::string& source) const
    {
        if (m_version == 0) failHeader(source);
        if (m_complete < m_wanted) {
            throw common::Error(source + ": holds " + std::to_string(m_complete) +
                                " complete rows, expected at least " + std::to_string(m_wanted));
        }
        return m_end;
    }

    int version() const { return m_version; }

private:
    static constexpr std::size_t kLongestHeader = 512;  // every known header is shorter

    [[noreturn]] void failHeader(const std::string& source) const
    {
        const std::string line = m_first.substr(0, std::min(m_first.size(), std::size_t{200}));
        throw common::Error(source + ": the first line is not this version's generations.csv header, got '" + line +
                            "' (rows could not be appended to it)");
    }

    std::int64_t m_wanted;
    std::int64_t m_complete = 0;
    bool m_quoted = false;
    int m_version = 0;         ///< the header's, once its line is complete
    std::size_t m_offset = 0;  ///< bytes taken before the current piece
    std::size_t m_end = 0;     ///< just after the last complete row (or the header) seen
    std::string m_first;       ///< the header line so far
};

}  // namespace

std::size_t generationsCsvPrefix(const std::string& text, std::int64_t rows, const std::string& source, int* version)
{
    RowEnds ends(rows);
    ends.feed(text.data(), text.size(), source);
    const std::size_t size = ends.end(source);
    if (version) *version = ends.version();
    return size;
}

std::size_t generationsCsvFilePrefix(const std::string& path, std::int64_t rows, int* version)
{
    // A run's own file: never read through a link (openJobFile refuses it by name).
    const int fd = openJobFile(path, O_RDONLY, "read");
    std::FILE* file = ::fdopen(fd, "rb");
    if (file == nullptr) {
        const int error = errno;
        ::close(fd);
        throw common::Error("cannot read " + path + ": " + std::strerror(error));
    }
    RowEnds ends(rows);
    char buffer[65536];
    try {
        for (;;) {
            const std::size_t got = std::fread(buffer, 1, sizeof buffer, file);
            if (ends.feed(buffer, got, path) || got < sizeof buffer) break;
        }
    } catch (...) {
        std::fclose(file);
        throw;
    }
    const int error = std::ferror(file) != 0 ? errno : 0;
    std::fclose(file);
    if (error != 0) throw common::Error("cannot read " + path + ": " + std::strerror(error));
    const std::size_t size = ends.end(path);
    if (version) *version = ends.version();
    return size;
}

int generationsCsvJobVersion(const std::string& dir, int runs)
{
    const std::string first = generationsCsvHeader(1) + "\n";
    for (int r = 0; r < runs; ++r) {
        const std::string path = generationsCsvPath(runFolderPath(dir, r));
        if (::access(path.c_str(), F_OK) != 0) continue;  // a run not started yet
        int fd = -1;
        try {
            fd = openJobFile(path, O_RDONLY, "read");  // no link followed, no FIFO waited on
        } catch (const common::Error&) {
            continue;  // its run says what is wrong with it
        }
        std::string head(first.size(), '\0');
        std::size_t got = 0;
        while (got < head.size()) {
            const ssize_t n = ::read(fd, head.data() + got, head.size() - got);
            if (n <= 0) break;
            got += static_cast<std::size_t>(n);
        }
        ::close(fd);
        if (got == head.size() && head == first) return 1;
    }
    return kGenerationsCsvVersion;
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
        row.run = parseIndex(cells[column["run"]], where + " run", kMaxRunIndex);
        row.stage = parseIndex(cells[column["stage"]], where + " stage", kMaxStageIndex);
        if (nameColumn != column.end()) row.stageName = cells[nameColumn->second];
        row.generation = parseIndex(cells[column["generation"]], where + " generation", kMaxGenerationIndex);
        row.best = parseNumber(cells[column["best"]], where + " best");
        row.mean = parseNumber(cells[column["mean"]], where + " mean");
        row.worst = parseNumber(cells[column["worst"]], where + " worst");
        for (const std::string& c : splitOnSemicolons(cells[column["mean_connections"]]))
            row.meanConnections.push_back(parseNumber(c, where + " mean_connections"));
        // Version 2's census: an empty cell is "not measured".
        const auto cell = [&](const char* name) -> const std::string* {
            const auto it = column.find(name);
            return it == column.end() || cells[it->second].empty() ? nullptr : &cells[it->second];
        };
        if (const std::string* c = cell("absent_equivalent"))
            row.absentEquivalent = parseIndex(*c, where + " absent_equivalent", kMaxCount);
        if (const std::string* c = cell("new_layer_drive_share"))
            row.newLayerDriveShare = parseNumber(*c, where + " new_layer_drive_share");
        if (const std::string* c = cell("touch_nothing"))
            row.touchNothing = parseIndex(*c, where + " touch_nothing", kMaxCount);
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace storage
