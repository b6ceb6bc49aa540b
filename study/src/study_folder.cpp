// study/src/study_folder.cpp: reading an evolve output folder back (manifest, summary.json, generations.csv).
#include "study/study_folder.h"

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/manifest.h"
#include "storage/summary_file.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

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

}  // namespace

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

}  // namespace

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

std::string unfinishedJob(const std::string& dir)
{
    try {
        const Manifest manifest = loadManifest(dir);
        if (manifest.endTime.empty()) return dir + ": the job has not finished (manifest.json has no end time)";
        const SummaryFile summary = loadSummary(dir);
        for (const SummaryRun& run : summary.perRun)
            if (!run.finished) return dir + ": run " + std::to_string(run.run) + " has not finished (summary.json)";
        if (summary.perRun.size() != manifest.runSeeds.size())
            return dir + ": summary.json has " + std::to_string(summary.perRun.size()) + " runs, manifest.json " +
                std::to_string(manifest.runSeeds.size());
        return "";
    } catch (const common::Error& e) {
        return e.what();
    }
}

bool studyFolderComplete(const std::string& dir) { return unfinishedJob(dir).empty(); }

std::string unfinishedFolder(const std::string& dir, bool figures)
{
    if (std::string why = unfinishedJob(dir); !why.empty()) return why;
    std::error_code ec;
    // The end of a job writes summary.json and the end time, then the figures, then report.html: a job stopped
    // in between has finished its runs but not its folder (evolve --resume DIR finishes it).
    if (figures && !fs::is_directory(fs::path(dir) / "figures", ec))
        return dir + ": no figures/ (the job stopped before its figures; plot " + dir + " draws them)";
    if (!fs::is_regular_file(fs::path(dir) / "report.html", ec))
        return dir + ": no report.html (the job stopped before its report; evolve --resume " + dir + " writes it)";
    return "";
}

StudyFolder loadStudyFolder(const std::string& dir)
{
    StudyFolder folder;
    folder.dir = dir;
    folder.manifest = loadManifest(dir);
    folder.experiment = recordedExperimentFromJson(folder.manifest.experiment, dir + "/manifest.json: experiment");
    if (!folder.manifest.endTime.empty())
        folder.wallSeconds = secondsBetween(folder.manifest.startTime, folder.manifest.endTime);
    folder.metrics = loadSummary(dir).metrics;
    for (int r = 0; r < static_cast<int>(folder.manifest.runSeeds.size()); ++r) {
        const std::string path = generationsCsvPath(runFolderPath(dir, r));
        folder.runs.push_back(parseGenerationsCsv(readFile(path, kMaxReadBytes, PathOrigin::JobFolder), path));
    }
    return folder;
}

}  // namespace study
