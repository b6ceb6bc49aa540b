// study/study_plan.h: a study's configuration (assets/studies/*.json): its jobs, sensitivity variants, seeds and the
// paper's claims its report measures.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace study {

/// One job of the main study: evolve --experiment EXPERIMENT into main/FOLDER.
struct MainJob {
    std::string folder;      ///< the folder under main/
    std::string experiment;  ///< the preset name
    std::string forkFrom;  ///< a main/ folder whose first stages the job takes over (evolve --fork-from); may be empty
};

/// One sensitivity variant: every sensitivity preset run with `flags` into sensitivity/<preset>-<label>.
struct SensitivityVariant {
    std::string label;               ///< e.g. "mutation-0.01"
    std::vector<std::string> flags;  ///< evolve flags, one word each (e.g. "--set", "world.lightOcclusion=false")
    std::string description;         ///< what the variant changes, for the report's table
    /// The presets it runs on: a subset of StudyPlan::sensitivityPresets, empty for all of them. A variant that
    /// changes a layer E1 lacks (the avoidance layer's initial gate) runs on layered only, and the report
    /// compares it with the main study's E1.
    std::vector<std::string> presets;
};

/// One row of the report's paper-versus-measured table: a stage of a main-study preset and what the paper reports.
struct ExperimentClaim {
    std::string id;      ///< the SPEC's experiment (and stage), e.g. "E5.2"
    std::string preset;  ///< the main-study preset it is read from ("layered": the merging folder's first stages)
    int stage = 0;
    std::string task;    ///< the reference task of its chance level and ceiling: photo-free, photo-obstacles,
                         ///< learning or learning-biased
    std::string retest;  ///< the stage's re-test on its own task
    std::string paper;   ///< what the paper reports
};

/// What the paper claims of one of the report's comparisons (the comparison's id, e.g. "E5.3 vs E1").
struct ComparisonClaim {
    std::string id;
    std::string paper;
};

/// What scripts/reproduce.sh runs and analyze report reads: the one list of jobs, variants and seeds.
struct StudyPlan {
    std::string name;
    std::string description;
    std::string world;                              ///< the world profile every job runs in (evolve --world NAME|FILE)
    std::vector<MainJob> main;                      ///< in run order
    std::vector<std::string> sensitivityPresets;    ///< the presets each variant is run on
    std::vector<SensitivityVariant> variants;       ///< in run order: most informative first
    std::vector<std::string> tableOrder;            ///< the variants' labels in the report's order (each once)
    int tinyVariants = 2;                           ///< variants the --tiny configuration runs (the first ones)
    std::uint64_t traceSeed = 2026;                 ///< replay --seed of the learning-layer traces
    int traceTrials = 10;                           ///< traced LEARN trials (replay --trials, one trace per trial)
    std::uint64_t referenceSeed = 2026;             ///< seed of the reference and diagnostic trials
    std::vector<ExperimentClaim> experimentClaims;  ///< the paper-versus-measured rows, in the table's order
    std::vector<ComparisonClaim> comparisonClaims;  ///< each comparison's claim, by id

    /// The claim of comparison `id`; throws common::Error naming the key claims.comparisons if the plan has none.
    const std::string& comparisonClaim(const std::string& id) const;

    /// The variants in tableOrder.
    std::vector<SensitivityVariant> variantsInTableOrder() const;
    /// The presets `variant` runs on (its own list, or sensitivityPresets).
    const std::vector<std::string>& presetsOf(const SensitivityVariant& variant) const;
};

/// Parses a study plan strictly: every key required (world a non-empty profile name or file), an unknown key is an error; labels and folders unique,
/// tableOrder a permutation of the labels, a variant's presets a non-empty subset of the sensitivity presets, forkFrom an earlier main folder, tinyVariants in 0..variants,
/// traceTrials >= 1, claims' ids unique, an experiment claim's task one of the four reference tasks and its stage >= 0.
/// Throws common::Error naming SOURCE and the key path.
StudyPlan parseStudyPlan(const std::string& text, const std::string& source);

/// Reads and parses the study plan file PATH.
StudyPlan loadStudyPlan(const std::string& path);

/// The plan as lines for scripts/reproduce.sh, fields separated by tabs, in run order:
///   world<TAB><world>
///   main<TAB>OUT/main/<folder><TAB><experiment>[<TAB>OUT/main/<forkFrom>]
///   sensitivity<TAB>OUT/sensitivity/<preset>-<label><TAB><preset><TAB><flag>...
///   trace<TAB><traceSeed><TAB><traceTrials>
/// Sensitivity lines are left out without `sensitivity`; with `tiny` only the first tinyVariants are listed.
std::string studyPlanLines(const StudyPlan& plan, const std::string& out, bool tiny, bool sensitivity);

}  // namespace study
