// study/study_folder.h: reading a finished evolve output folder back for the reproduction's analysis:
// the manifest, summary.json's per-run metrics and every run's generations.csv.
#pragma once

#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "storage/generations_csv.h"
#include "storage/output_folder.h"
#include "storage/summary_file.h"

namespace study {

/// A finished evolve output folder.
struct StudyFolder {
    std::string dir;
    evolution::ExperimentConfig experiment;  ///< the manifest's recorded configuration
    storage::Manifest manifest;
    std::vector<std::vector<storage::SummaryMetric>> metrics;  ///< summary.json: per stage, per metric, per run
    std::vector<std::vector<storage::GenerationRow>> runs;     ///< per run, its generations.csv rows in file order
    double wallSeconds = 0.0;                                  ///< manifest endTime - startTime (0 if unknown)

    /// The per-run values of a summary metric ("best_fitness", "retest.learning.mean", ...) of `stage`.
    /// Throws common::Error naming the folder, stage and metric.
    const std::vector<double>& metric(int stage, const std::string& name) const;
    /// Per run, the `column` ("best", "mean" or "worst") of (stage, generation); throws if a run lacks the row.
    std::vector<double> atGeneration(int stage, int generation, const std::string& column) const;
    /// Per run, the mean of `column` over generations first..last (inclusive) of `stage`.
    std::vector<double> blockMean(int stage, int first, int last, const std::string& column) const;
    /// Per generation of `stage`, the mean over runs of `column`.
    std::vector<double> runMeanCurve(int stage, const std::string& column) const;
    /// Generations in `stage` (the first run's count).
    int generations(int stage) const;
};

/// Why DIR is not a finished job, or "" if it is: a manifest with an end time and a summary.json whose runs all
/// finished (its data are complete; figures and report.html are not looked at).
std::string unfinishedJob(const std::string& dir);
/// unfinishedJob(DIR).empty().
bool studyFolderComplete(const std::string& dir);
/// Why DIR is not a finished folder, or "" if it is: a finished job (unfinishedJob) whose report.html was written,
/// and its figures/ too unless `figures` is false (for a caller that draws them itself, as scripts/reproduce.sh).
std::string unfinishedFolder(const std::string& dir, bool figures);

/// Loads DIR (manifest.json, summary.json, run-*/generations.csv). Throws common::Error naming the file.
StudyFolder loadStudyFolder(const std::string& dir);

/// Seconds between two ISO 8601 UTC stamps ("2026-12-13T04:15:00Z"); throws common::Error on a bad stamp.
double secondsBetween(const std::string& startUtc, const std::string& endUtc);

}  // namespace study
