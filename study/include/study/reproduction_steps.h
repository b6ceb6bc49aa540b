// study/reproduction_steps.h: the named steps of `analyze report` (study/reproduction_report.h): the study's folders,
// the reference scores, the comparisons with the paper's claims (the study plan's) and the sensitivity rows, each a
// computation (reproduction_study.cpp), and the Markdown and JSON tables made from them (reproduction_tables.cpp).
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/summary.h"
#include "evolution/task.h"
#include "evolution/trial_score.h"
#include "study/comparisons.h"
#include "study/reproduction_report.h"
#include "study/study_folder.h"
#include "study/study_plan.h"

namespace study {

// ---------------------------------------------------------------- the study's folders

inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// A reproduction study's finished run folders (scripts/reproduce.sh's --out) and the plan they were run from.
struct ReproductionStudy {
    StudyPlan plan;
    std::map<std::string, StudyFolder> main;         ///< by preset of plan.experimentClaims
    std::map<std::string, StudyFolder> sensitivity;  ///< by folder name, "monolithic-mutation-0.01", ...

    /// The main-study folder of `preset`; throws std::out_of_range for a preset no claim names.
    const StudyFolder& folder(const std::string& preset) const { return main.at(preset); }
};

/// The main-study folder of a preset. E5 is not run on its own: the merging preset's stages 0-2 are the layered
/// preset's three stages with the same seeds (checked bit for bit against E6b's), so E5 is read from them.
std::string mainFolderName(const std::string& preset);

/// Reads DIR/main/ (every claim's preset, required complete) and DIR/sensitivity/ (the plan's variants that are
/// complete). Throws common::Error naming the missing or unfinished folder.
ReproductionStudy loadReproductionStudy(const std::string& dir, const StudyPlan& plan);

/// The reference task of a claim: "photo-free", "photo-obstacles" (10 obstacles), "learning", "learning-biased"
/// (P(A) = 2/3).
evolution::TaskConfig referenceTask(const std::string& key);

/// "retest.<retest>.<field>", a summary metric's name.
std::string retestMetric(const std::string& retest, const std::string& field);

// ---------------------------------------------------------------- reference scores

/// The chance levels and ceilings the measured figures are read against.
struct ReferenceScores {
    std::map<std::string, std::map<std::string, evolution::TrialScore>> byTask;  ///< task -> reference -> score
    std::map<std::string, evolution::TrialScore> chance;                         ///< chanceKey -> random genomes
};

/// "<preset>/<stage>", the key of a stage's chance level.
std::string chanceKey(const std::string& preset, int stage);
/// The reference controllers of the reference table, in its column order.
const std::vector<std::string>& referenceNames();
/// The reference controller that is a task's ceiling: follower, follower-avoid or ideal-learner.
std::string ceilingName(const std::string& task);
/// Every reference controller on every reference task (options.trials trials) and each claim's stage's random
/// genomes (options.randomGenomes, each on max(5, trials / 5) trials). options.seed must be set.
ReferenceScores scoreReferences(const ReproductionStudy& study, const ReproductionReportOptions& options);

/// Per run of a layered folder: the ideal learner in front of the run's L1+L2 (stage-1-best.json), on LEARN.
std::vector<evolution::TrialScore> idealLearnerDiagnostic(const StudyFolder& layered, int trials,
                                                          const ReproductionReportOptions& options);
/// The means of `scores`, in order.
std::vector<double> meansOf(const std::vector<evolution::TrialScore>& scores);

// ---------------------------------------------------------------- the comparisons

/// The mean connection-layer size per run in (stage, generation), averaged over the connection layers (NaN for a
/// run without that row).
std::vector<double> connectionSizes(const StudyFolder& folder, int stage, int generation);
/// SPEC section 6's neutral expectation of a connection layer's size after `events` mutation events from empty.
double neutralExpected(double mutationRate, double addFactor, int events);
/// The paper's comparisons, in the report's order, each with its claim from study.plan.
std::vector<Comparison> mainComparisons(const ReproductionStudy& study, const ReferenceScores& refs,
                                        const std::vector<evolution::TrialScore>& diagnostic,
                                        const std::vector<double>& neutral);
/// Wilcoxon of E1's per-run mean population fitness against 0, per block of 10 generations (SPEC section 7), each
/// with `claim`.
std::vector<Comparison> e1Blocks(const StudyFolder& e1, const std::string& claim);
/// The report's success rule: a re-test mean at least halfway from chance to the ceiling.
bool successful(double retestMean, double chance, double ceiling);

// ---------------------------------------------------------------- sensitivity

/// One row of the sensitivity table: E1 and E5 of one variant (or of the main study).
struct SensitivityRow {
    std::string label;
    std::string what;
    int runsE1 = 0;
    int runsE5 = 0;
    double e1Retest = kNan;
    int e1BlocksZero = 0;  ///< generation blocks whose mean population fitness does not differ from 0
    int e1Blocks = 0;
    double e51 = kNan;
    double e52 = kNan;
    double e52Lesion = kNan;
    double pE52 = kNan;
    double e53 = kNan;
    double pE53vsE1 = kNan;
    double idealEvolved = kNan;  ///< the ideal learner in front of the variant's E5 L1+L2 (median over runs)
    double idealCeiling = kNan;  ///< the ideal-learner reference in the variant's world
    bool e53BeatsE1 = false;
    bool e1AtZero = false;
    bool e52BeatsL1 = false;
};

/// The main study's row, then one per variant in the plan's table order that has its layered folder (and its E1
/// folder, unless the variant does not run on monolithic: then E1 is the main study's).
std::vector<SensitivityRow> sensitivityRows(const ReproductionStudy& study, const ReproductionReportOptions& options);

// ---------------------------------------------------------------- tables (Markdown, with the same figures as JSON)

/// `value` with `digits` decimals, or "–" when it is not finite.
std::string figureText(double value, int digits = 3);
/// A p-value: 3 decimals, or 1.0e-04 form below 0.001; "–" when not finite.
std::string pValueText(double p);
/// "median [q1, q3]".
std::string medianIqr(const evolution::Summary& s, int digits = 3);
nlohmann::json summaryJson(const evolution::Summary& s);
nlohmann::json scoreJson(const evolution::TrialScore& s);
nlohmann::json comparisonJson(const Comparison& c);

/// The comparison tables' header and one row.
extern const char* const kComparisonHeader;
std::string comparisonRow(const Comparison& c);

/// Each table returns its Markdown and sets `out` to its figures.
std::string experimentTable(const ReproductionStudy& study, const ReferenceScores& refs, nlohmann::json& out);
std::string referenceTable(const ReferenceScores& refs, nlohmann::json& out);
std::string chanceTable(const ReproductionStudy& study, const ReferenceScores& refs, nlohmann::json& out);
std::string diagnosticTable(const StudyFolder& e5, const std::vector<evolution::TrialScore>& diagnostic,
                            nlohmann::json& out);
std::string curveTable(const ReproductionStudy& study, nlohmann::json& out);
/// E6b's connection sizes at a few generations beside the neutral-drift control and SPEC section 6's formula.
std::string connectionDriftTable(const StudyFolder& e6b, const std::vector<double>& neutral, nlohmann::json& out);
std::string sensitivityTable(const std::vector<SensitivityRow>& rows, nlohmann::json& out);
std::string wallTimeTable(const ReproductionStudy& study, double scriptSeconds, nlohmann::json& out);

}  // namespace study
