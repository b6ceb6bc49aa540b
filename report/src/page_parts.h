// report/src/page_parts.h: what page.cpp (one folder's data) and compare_data.cpp (the comparison) share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/summary_file.h"
#include "study/study_folder.h"

namespace report::detail {

/// A folder read for the page: its data, its condition's label and per stage its chance level.
struct LoadedFolder {
    study::StudyFolder study;
    std::string label;           ///< the condition's label, everywhere on the page
    std::vector<double> chance;  ///< per stage; NaN without reference lines
};

/// `v`, or null if it is not finite (JSON has no NaN).
nlohmann::json number(double v);

/// Stage `stage`'s summary metric `name`, or nullptr.
const storage::SummaryMetric* findMetric(const study::StudyFolder& folder, int stage, const std::string& name);

/// n, mean, median, q1, q3, IQR, min and max of the finite `values`, as {"metric": name, ...}.
nlohmann::json summaryRow(const std::string& name, const std::vector<double>& values);

/// The comparison block of the page (format in report/page.h, reportData): stages matched by name and task, per
/// matched stage and metric every condition's values and summary, Mann-Whitney U against `control` with Holm's
/// correction over every test of the block, Wilcoxon against chance, and what each condition differs in.
nlohmann::json comparisonJson(const std::vector<LoadedFolder>& folders, std::size_t control);

}  // namespace report::detail
