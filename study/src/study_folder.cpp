// study/src/study_folder.cpp: reading an evolve output folder back (manifest, summary.json, generations.csv).
#include "study/study_folder.h"

#include <cstdio>
#include <filesystem>
#include <new>
#include <limits>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/manifest.h"
#include "storage/user_file.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

double jsonNumber(const nlohmann::json& value)
{
    return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

/// Days since 1970-01-01 of a civil date (Howard Hinnant's algorithm), so no time zone is involved.
long long daysFromCivil(long long y, unsigned m, unsigned d)
{
    y -= m <= 2;
    const long long era = (y >= 0 ? y : y - 399) / 400;
    const unsigned yoe = static_cast<unsigned>(y - era * 400);
    const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + static_cast<long long>(doe) - 719468;
}

double epochSeconds(const std::string& stamp)
{
    int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
    char z = 0;
    if (std::sscanf(stamp.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &y, &mo, &d, &h, &mi, &s, &z) != 7 || z != 'Z')
        throw common::Error("time stamp '" + stamp + "': expected YYYY-MM-DDTHH:MM:SSZ");
    return static_cast<double>(daysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) * 86400 +
                               h * 3600 + mi * 60 + s);
}

} // namespace

const std::vector<double>& StudyFolder::metric(int stage, const std::string& name) const
{
    if (stage < 0 || stage >= static_cast<int>(metrics.size()))
        throw common::Error(dir + ": no stage " + std::to_string(stage) + " in summary.json");
    for (const SummaryMetric& m : metrics[static_cast<std::size_t>(stage)])
        if (m.name == name) return m.perRun;
    throw common::Error(dir + ": summary.json stage " + std::to_string(stage) + " has no metric '" + name + "'");
}

namespace {

double columnOf(const GenerationRow& row, const std::string& column)
{
    if (column == "best") return row.best;
    if (column == "mean") return row.mean;
    if (column == "worst") return row.worst;
    throw common::Error("generations.csv column '" + column + "': expected best, mean or worst");
}

} // namespace

std::vector<double> StudyFolder::atGeneration(int stage, int generation, const std::string& column) const
{
    return blockMean(stage, generation, generation, column);
}

std::vector<double> StudyFolder::blockMean(int stage, int first, int last, const std::string& column) const
{
    std::vector<double> perRun;
    for (std::size_t r = 0; r < runs.size(); ++r) {
        double sum = 0.0;
        int count = 0;
        for (const GenerationRow& row : runs[r]) {
            if (row.stage == stage && row.generation >= first && row.generation <= last) {
                sum += columnOf(row, column);
                ++count;
            }
        }
        if (count != last - first + 1)
            throw common::Error(dir + ": run " + std::to_string(r) + " has " + std::to_string(count) +
                                " rows for stage " + std::to_string(stage) + " generations " + std::to_string(first) +
                                ".." + std::to_string(last) + ", expected " + std::to_string(last - first + 1));
        perRun.push_back(sum / count);
    }
    return perRun;
}

int StudyFolder::generations(int stage) const
{
    int count = 0;
    if (!runs.empty())
        for (const GenerationRow& row : runs.front()) count += row.stage == stage;
    return count;
}

std::vector<double> StudyFolder::runMeanCurve(int stage, const std::string& column) const
{
    std::vector<double> curve;
    for (int g = 0; g < generations(stage); ++g) {
        const std::vector<double> values = atGeneration(stage, g, column);
        double sum = 0.0;
        for (double v : values) sum += v;
        curve.push_back(sum / static_cast<double>(values.size()));
    }
    return curve;
}

double secondsBetween(const std::string& startUtc, const std::string& endUtc)
{
    return epochSeconds(endUtc) - epochSeconds(startUtc);
}

bool studyFolderComplete(const std::string& dir)
{
    try {
        const Manifest manifest = loadManifest(dir);
        if (manifest.endTime.empty()) return false;
        const nlohmann::json summary = nlohmann::json::parse(readUserFile((fs::path(dir) / "summary.json").string(), FileKind::Summary));
        for (const nlohmann::json& run : summary.at("perRun"))
            if (!run.at("finished").get<bool>()) return false;
        return summary.at("perRun").size() == manifest.runSeeds.size();
    } catch (const std::exception&) {
        return false;
    }
}

StudyFolder loadStudyFolder(const std::string& dir)
{
    StudyFolder folder;
    folder.dir = dir;
    folder.manifest = loadManifest(dir);
    folder.experiment = recordedExperimentFromJson(folder.manifest.experiment, dir + "/manifest.json: experiment");
    if (!folder.manifest.endTime.empty())
        folder.wallSeconds = secondsBetween(folder.manifest.startTime, folder.manifest.endTime);

    const std::string summaryPath = (fs::path(dir) / "summary.json").string();
    nlohmann::json summary;
    try {
        summary = nlohmann::json::parse(readUserFile(summaryPath, FileKind::Summary));
        for (const nlohmann::json& stage : summary.at("stages")) {
            std::vector<SummaryMetric> metrics;
            for (const auto& [name, entry] : stage.at("metrics").items()) {
                SummaryMetric m{name, {}};
                for (const nlohmann::json& v : entry.at("runs")) m.perRun.push_back(jsonNumber(v));
                metrics.push_back(std::move(m));
            }
            folder.metrics.push_back(std::move(metrics));
        }
    } catch (const common::Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;  // the app's "out of memory", not a broken summary
    } catch (const std::exception& e) {
        throw common::Error(summaryPath + ": " + e.what());
    }
    for (int r = 0; r < static_cast<int>(folder.manifest.runSeeds.size()); ++r) {
        const std::string path = generationsCsvPath(runFolderPath(dir, r));
        folder.runs.push_back(parseGenerationsCsv(readFile(path, kMaxReadBytes, PathOrigin::JobFolder), path));
    }
    return folder;
}

} // namespace study
