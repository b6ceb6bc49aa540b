// report/inputs.h: what `report` is asked to show: bare job folders, or a study folder (STUDY_DIR/study.json, the
// study command's resolved plan) whose jobs come with their labels and control.
#pragma once

#include <string>
#include <vector>

namespace report {

/// The folders of one page, each with its condition's label.
struct ReportInputs {
    std::vector<std::string> dirs;    ///< job folders, in the page's order
    std::vector<std::string> labels;  ///< per folder (empty: derive them, report/comparison.h derivedLabels)
    std::string control;              ///< the control's label (empty: the first folder)
    std::string study;                ///< the study's name (empty: bare folders)
    std::string studyDir;             ///< the study folder (empty: bare folders)
};

/// True if DIR holds a study.json (a study folder, not a job).
bool isStudyFolder(const std::string& dir);

/// STUDY_DIR/study.json read for the page: "name" (optional), "control" (optional, one of the labels) and "jobs",
/// each {"label": non-empty, unique; "folder": a relative path inside STUDY_DIR}; every other key is the study
/// command's and is not looked at. Throws common::Error "STUDY_DIR/study.json: key path: what was expected".
ReportInputs loadStudyInputs(const std::string& studyDir);

/// What the command line names: one study folder, or job folders with optional `labels` (one per folder) and a
/// `control` label. A study folder among several folders, --label with a study folder, a path that is not a
/// folder, or one folder given twice (also through a link: compared by real path) is refused with one line naming
/// it. The folders' contents are checked when they are read (report::reportData).
ReportInputs resolveInputs(const std::vector<std::string>& args, const std::vector<std::string>& labels,
                           const std::string& control);

}  // namespace report
