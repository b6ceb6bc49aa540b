// report/page.h: the self-contained HTML report of one or more evolve output folders (apps/report, evolve).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/atomic_file.h"

namespace report {

/// What goes into a page besides the folders.
struct ReportOptions {
    int trialsPerRun = 2;                  ///< replays per run: the final best on its first N recorded trials (0: none)
    int referenceTrials = 20;              ///< fresh trials per reference for each stage's chance and ceiling lines
                                           ///< (0: no lines)
    std::uint64_t referenceSeed = 1;       ///< reference trial t has seed deriveSeed({referenceSeed, t})
    int threads = 1;                       ///< threads for the reference scores (results do not depend on it)
    std::vector<std::string> controllers;  ///< further controller files to replay (their first trialsPerRun trials,
                                           ///< at least one)
    std::vector<std::string> references;   ///< reference controllers to replay (evolution/reference_controllers.h
                                           ///< names) on fresh LEARN trials with 10 obstacles, seeded as
                                           ///< deriveSeed({referenceSeed, t}), trialsPerRun of them (at least one)
    std::vector<std::string> labels;       ///< per folder, its label (empty: report::derivedLabels)
    std::string control;                   ///< the label of the folder the others are rank-tested against (empty: the
                                           ///< first)
    std::string study;                     ///< the study's name when the folders are a study's jobs (empty: none)
    std::string program = "report";        ///< the writer's name, shown on the page
    std::string generated;                 ///< UTC time of writing, shown on the page (empty: now)

    /// Throws common::Error naming the field (trialsPerRun, referenceTrials and threads in range).
    void validate() const;
};

/// The page's data (format "layered-evolution-report", version 1): per folder its manifest, per stage the fitness
/// curves over runs (best and population mean: mean, min, max per generation), chance and ceiling lines (the
/// `stationary` and `oracle` references on the stage's task, scored like the stage's fitness), the summary
/// metrics, every run's final best and re-tests; with several folders a comparison (stages matched by name and
/// task kind; per matched stage and metric every condition's per-run values and summary, Mann-Whitney U of each
/// against the control with Holm's correction over the block, Wilcoxon signed-rank against the chance level; what
/// each condition's experiment differs in from the control's); and the replays, exact re-runs of each run's final
/// best (run-NNN/best.json) recorded step by step. Every folder is named by its label (options.labels, else
/// derived). Throws common::Error naming the folder or file (not a finished evolve folder, a malformed file), a
/// label given twice or an unknown control.
nlohmann::json reportData(const std::vector<std::string>& dirs, const ReportOptions& options);

/// The whole HTML file: a Content-Security-Policy that forbids every network fetch, the style, the data as
/// JSON (every '<' escaped) and the viewer script (assets/report/viewer.js), all inline.
std::string reportHtml(const nlohmann::json& data);

/// At most this many points per curve on the page (a stage's best and population-mean curves, each mean, min and
/// max over runs): at most 21 bytes a number, so a stage's curves take at most ~70 kB of the page whatever the
/// generations (10 runs of 10^5 generations: 42 kB, 7.8 MB unthinned). Every preset's stages (up to 400 generations)
/// are drawn point for point.
inline constexpr std::size_t kMaxCurvePoints = 500;

/// The generations of a `count`-generation curve the page keeps, in order: all of them when count <=
/// kMaxCurvePoints; else the first, the last, each of `wanted` (the best ones) and a uniform subset in between,
/// kMaxCurvePoints in all at most. Deterministic: the same curve always gives the same points.
std::vector<std::size_t> keptGenerations(std::size_t count, const std::vector<std::size_t>& wanted);

/// "DIR/run-NNN: why" for each run reportData left out of the page's replays (its best.json missing), as the
/// page says it in the folder's "leftOut".
std::vector<std::string> leftOutRuns(const nlohmann::json& data);

/// reportData + reportHtml, written to `path` atomically (a link at DIR/report.html replaced, never followed;
/// `origin` UserNamed for a path the user typed, `report -o FILE`). Returns the file's size in bytes; `leftOut` (if
/// given) receives leftOutRuns, for the caller to print.
std::size_t writeReport(const std::vector<std::string>& dirs, const std::string& path, const ReportOptions& options,
                        storage::PathOrigin origin = storage::PathOrigin::JobFolder,
                        std::vector<std::string>* leftOut = nullptr);

}  // namespace report
