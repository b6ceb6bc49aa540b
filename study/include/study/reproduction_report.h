// study/reproduction_report.h: `analyze report`: the study's Markdown and JSON results (docs/reproduction: tables, data,
// figures) from the run folders; the HTML report of output folders is report/page.h's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace study {

/// What `analyze report` reads and writes.
struct ReproductionReportOptions {
    std::string study;           ///< the --out folder of scripts/reproduce.sh (main/, sensitivity/)
    std::string docs;            ///< where results.md, results.json, data/ and figures/ go
    std::string plan;            ///< the study plan (assets/studies/reproduction.json): variants and seeds
    std::string traces;          ///< folder of trial-*.csv from replay --trace (may be empty: no analysis)
    std::string learner;         ///< the traced controller file
    int trials = 500;            ///< fresh trials per reference controller and diagnostic
    int randomGenomes = 20;      ///< random genomes per chance level (each on trials / 5 trials, >= 5)
    int diagnosticTrials = 500;  ///< trials of the ideal-learner diagnostic per E5 run
    std::optional<std::uint64_t>
        seed;  ///< seed of the reference and diagnostic trials; unset: the plan's referenceSeed
    int threads = 1;
    double wallSeconds = 0.0;  ///< scripts/reproduce.sh's time before the report (recorded as given)
};

/// Runs the whole analysis and writes DOCS/results.md, DOCS/results.json, DOCS/data/ (manifests, summaries,
/// generations.csv of every job) and DOCS/figures/ (each job's fitness.png and .svg). Returns a one-line
/// message. Throws common::Error naming the missing folder or file.
std::string writeReproductionReport(const ReproductionReportOptions& options);

/// The run whose stage 2 (E5.3: the layered and merging presets) scored best on its LEARN re-test:
/// DIR/run-<r>/stage-2-best.json.
std::string bestLearnerFile(const std::string& dir);

}  // namespace study
