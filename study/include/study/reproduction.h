// study/reproduction.h: the analysis of the reproduction (issue 6): reference scores on fresh trials,
// the paper's comparisons as rank tests, the neutral-drift control of the connection layers (SPEC section 6),
// the learning-layer trace analysis (paper 3.2.4), and the report that writes the tables.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/reference_controllers.h"
#include "evolution/summary.h"
#include "study/rank_tests.h"
#include "study/study_folder.h"
#include "evolution/task.h"

namespace study {

/// A controller's score on fresh trials.
struct TrialScore {
    int trials = 0;
    double mean = 0.0;          ///< mean trial fitness
    double worstOf5Mean = 0.0;  ///< mean over consecutive groups of 5 of the group's worst (the paper's min-of-5)
    double meanDistance = 0.0;  ///< cm
    double meanRight = 0.0;     ///< right touches per trial
    double meanWrong = 0.0;     ///< wrong touches per trial
};

/// The score of a set of trial results (groups of 5 in order; a shorter last group counts as a group).
TrialScore scoreOf(const std::vector<evolution::TrialResult>& trials);

/// Runs `reference` on `trials` fresh trials seeded deriveSeed({seed, t}) over `threads` threads; the result does
/// not depend on `threads`.
TrialScore scoreReference(const evolution::ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                          const evolution::TrialContext& context, int trials, std::uint64_t seed, int threads);

/// A random genome of `layout` (every layer drawn as a fresh stage's would be), seeded by `seed`.
evolution::ReferenceController randomReference(const controller::ControllerLayout& layout, std::uint64_t seed);

/// What the paper claims about a comparison.
enum class Expectation {
    Greater,       ///< a is significantly above b (p < alpha, median a > median b)
    Less,          ///< a is significantly below b
    NotDifferent,  ///< no significant difference (p >= alpha)
    NotGreater,    ///< a is not significantly above b
};
const char* toString(Expectation expectation);

/// One of the paper's comparisons, measured.
struct Comparison {
    std::string id;          ///< e.g. "E5.3 vs E1"
    std::string claim;       ///< the paper's claim, in words
    std::string measure;     ///< what a and b are
    std::string test;        ///< "Mann-Whitney U", "Wilcoxon signed-rank, paired", "Wilcoxon signed-rank vs 0"
    Expectation expectation = Expectation::Greater;
    evolution::Summary a;
    evolution::Summary b;               ///< n = 0 for a one-sample test
    double mu = 0.0;         ///< the one-sample test's reference value
    TestResult result;
    bool agrees = false;     ///< the measured outcome is what the paper claims, at alpha
};

inline constexpr double kAlpha = 0.05;  ///< significance level of every comparison

/// Whether a test outcome agrees with an expectation (medians give the direction).
bool agreesWith(Expectation expectation, const TestResult& result, double medianA, double medianB);

/// Mann-Whitney U of two independent samples (runs of two experiments).
Comparison compareSamples(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          const std::vector<double>& b, Expectation expectation);
/// Wilcoxon signed-rank of the paired differences a - b (the same runs measured two ways).
/// Throws common::Error if the sizes differ.
Comparison comparePaired(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                         const std::vector<double>& b, Expectation expectation);
/// One-sample Wilcoxon signed-rank of a against mu.
Comparison compareToValue(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          double mu, Expectation expectation);

/// SPEC section 6's neutral expectation of a connection layer's size after k mutation events from empty:
/// E[n_k] = addFactor (1 - (1 - p_m)^k) (the fixed point of n' = (1 - p_m) n + addFactor p_m, times 1 - (1-p_m)^k).
double neutralConnectionSize(double mutationRate, double addFactor, int mutations);

/// The neutral-drift control of SPEC section 6: stage `stage` of `experiment` (which must evolve connection
/// layers) run with the real breeding operator but a random fitness (uniform, fresh each generation), from N
/// clones with empty connection layers. Returns, per generation 0..G-1, the mean connection-layer size over the
/// population and the connection layers, averaged over `replicates` replicates (generation g is the population
/// evaluated in generation g, as generations.csv's mean_connections).
std::vector<double> neutralConnectionDrift(const evolution::ExperimentConfig& experiment, int stage, int replicates,
                                           std::uint64_t seed);

/// What a learning layer output in one phase of its lives.
struct OutputPhase {
    int steps = 0;
    double mean = 0.0;
    double min = 0.0;
    double max = 0.0;
};

/// The learning-layer analysis of paper 3.2.4 over replay --trace files of an L1+L2+L3 controller.
struct LearningTraceAnalysis {
    int trials = 0;
    int trialsWithWrongTouch = 0;
    int switched = 0;                 ///< trials whose output was < 0.5 at the first wrong touch and > 0.5 within 10 steps
    int rightTouches = 0;
    int wrongTouches = 0;
    OutputPhase beforeFirstTouch;     ///< the default output (steps up to and including the first touch)
    OutputPhase afterWrongTouch;      ///< steps after a wrong touch, up to the next touch
    OutputPhase afterRightTouch;      ///< steps after a right touch, up to the next touch
};

/// Analyses trace CSVs (replay's columns; `outputColumn` is the learning layer's output, e.g. "learning_out0").
/// Throws common::Error naming the trace and the missing column.
LearningTraceAnalysis analyzeLearningTraces(const std::vector<std::string>& csvTexts,
                                            const std::vector<std::string>& sources, const std::string& outputColumn);

/// What `analyze report` reads and writes.
struct ReportOptions {
    std::string study;                  ///< the --out folder of scripts/reproduce.sh (main/, sensitivity/)
    std::string docs;                   ///< where results.md, results.json, data/ and figures/ go
    std::string traces;                 ///< folder of trial-*.csv from replay --trace (may be empty: no analysis)
    std::string learner;                ///< the traced controller file
    int trials = 500;                   ///< fresh trials per reference controller and diagnostic
    int randomGenomes = 20;             ///< random genomes per chance level (each on trials / 5 trials, >= 5)
    int diagnosticTrials = 500;         ///< trials of the ideal-learner diagnostic per E5 run
    std::uint64_t seed = 2026;          ///< seed of the reference and diagnostic trials
    int threads = 1;
    double wallSeconds = 0.0;           ///< scripts/reproduce.sh's time before the report (recorded as given)
};

/// Runs the whole analysis and writes DOCS/results.md, DOCS/results.json, DOCS/data/ (manifests, summaries,
/// generations.csv of every job) and DOCS/figures/ (each job's fitness.png and .svg). Returns a one-line
/// message. Throws common::Error naming the missing folder or file.
std::string writeReproductionReport(const ReportOptions& options);

/// The run whose stage 2 (E5.3: the layered and merging presets) scored best on its LEARN re-test:
/// DIR/run-<r>/stage-2-best.json.
std::string bestLearnerFile(const std::string& dir);

} // namespace study
