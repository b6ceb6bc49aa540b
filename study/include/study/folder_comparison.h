// study/folder_comparison.h: `analyze compare A B`: two finished jobs' last stages, metric by metric, with the
// Mann-Whitney U test over runs (the layer-stack presets: layered against all at once).
#pragma once

#include <string>
#include <vector>

#include "study/rank_tests.h"
#include "study/study_folder.h"

namespace study {

/// One metric of both folders' last stages, per run.
struct MetricComparison {
    std::string metric;     ///< a summary.json metric, e.g. "retest.learning.mean"
    std::vector<double> a;  ///< per run of the first folder
    std::vector<double> b;  ///< per run of the second
    TestResult test;        ///< mannWhitneyU(a, b); U is the first folder's
};

/// The comparison of two folders' last stages.
struct FolderComparison {
    std::string a, b;  ///< the folders
    std::string experimentA, experimentB;
    std::string stageA, stageB;  ///< the last stages' names
    std::vector<MetricComparison> metrics;
};

/// `metrics` of the last stage of each folder (empty: every metric both last stages have, in the first's order).
/// Throws common::Error naming the folder and metric one of them lacks.
FolderComparison compareFolders(const StudyFolder& a, const StudyFolder& b,
                                const std::vector<std::string>& metrics = {});

/// A Markdown table: metric, each folder's median [q1, q3] (n), U and the two-sided p.
std::string formatFolderComparison(const FolderComparison& comparison);

}  // namespace study
