// evolution/experiment.h: an experiment as data: GA, world, and a list of stages (the schedules).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "controller/layout_definition.h"
#include "controller/paper_layouts.h"
#include "controller/plasticity.h"
#include "evolution/ga_config.h"
#include "evolution/task.h"
#include "sim/world_config.h"

namespace evolution {

/// Mono-9 with the conditional input in the feedback slot (SPEC A7; E1c, E1d, E2): the embedded layout a stage names
/// for it (assets/layouts/mono-conditional.json).
inline constexpr const char* kMonoConditionalController = "mono-conditional";

/// Where a stage's starting population comes from.
enum class Inherit {
    None,        ///< a fresh random population (monolithic, modularised, a layered stage 1)
    Population,  ///< the previous stage's population carries on (incremental); the layouts must be equal
    Best,        ///< every genome starts from the previous stage's best: layers with the same name are
                 ///< copied, new layers are random per genome (layered); with no new layer, N clones (merging)
};

Inherit parseInherit(const std::string& text);  ///< "none" / "population" / "best"
const char* toString(Inherit inherit);

/// "Desired fitness reached": the stage ends once the best is >= threshold for `generations` in a row.
struct StopRule {
    double threshold = 0.0;
    int generations = 1;
};

/// A re-test of the stage's final best genome on fresh trials, possibly with layers lesioned.
struct Retest {
    std::string name;  ///< e.g. "photo-free", "without-avoidance"
    TaskConfig task;
    int trials = 500;
    std::vector<std::string> lesion;  ///< layer names disabled during the re-test
};

/// One stage of an experiment.
struct StageConfig {
    std::string name;  ///< e.g. "phototaxis"
    /// An embedded layout's name (controller::embeddedLayoutNames(), built with the experiment's layoutOptions), or
    /// `layout`'s name when the stage gives its own.
    std::string controller = controller::kL1Layout;
    /// A layout the experiment file gives (inline or by file), taken as written: layoutOptions do not apply to it,
    /// but for conditionalReading (how a layer reads a higher layer's signal, not the layout's shape).
    std::optional<controller::LayoutDefinition> layout;
    TaskConfig task;
    int generations = 100;  ///< [P]
    Inherit inherit = Inherit::None;
    std::vector<std::string> frozen;  ///< layer names that do not mutate in this stage
    bool connectionLayers = false;    ///< E6b: evolve the layout's connection layers (start empty)
    std::optional<StopRule> stopRule;
    std::vector<Retest> retests;
    /// A labelled sensitivity choice, never a preset's: the bias weight each gate new in this stage (StagePlan::freshGates)
    /// starts at in every genome of the initial population, its other genes drawn as usual. Empty: drawn like
    /// every weight ([P]). The new layer must be fixed, without hidden units and with a bias input.
    std::optional<double> initialGateBias;
};

/// A whole experiment: every value a run uses, recorded in its manifest.
struct ExperimentConfig {
    std::string name;          ///< preset name, e.g. "layered"
    std::string id;            ///< the SPEC's experiment ID, e.g. "E5"
    std::string paperSection;  ///< e.g. "3.2.4"
    std::string description;   ///< one line
    std::uint64_t seed = 1;    ///< run r uses deriveSeed({seed, r})
    int runs = 10;             ///< [P]
    GaConfig ga;
    /// The world profile `world` was built on (storage/world_profile.h): an embedded profile's name, or
    /// "file:PATH". A label only: `world` holds every value. Files without the key are in "spec-v2".
    std::string worldProfile = "spec-v2";
    sim::WorldConfig world;
    controller::PlasticityConfig plasticity;
    controller::PaperLayoutOptions layoutOptions;
    std::vector<StageConfig> stages;
    /// Generations (0-based, increasing, below every stage's `generations`) at whose end each stage's rank-1 genome
    /// is re-tested on the stage's re-tests, with the final re-test's seeds (run-<r>/retests-by-generation.csv).
    /// Empty: none (files as before the key existed).
    std::vector<int> retestAt;

    /// Throws common::Error naming the stage and field ("stages[1] 'avoidance'.frozen: no layer named
    /// 'x' in L1+L2"), and the nested configs' errors.
    void validate() const;
};

/// True if `name` is an embedded layout's (controller::isEmbeddedLayout).
bool isStageController(const std::string& name);
/// Seeds, all derived by hashing (SPEC section 3 "RNG"): results do not depend on order or threads.
std::uint64_t runSeed(std::uint64_t experimentSeed, int run);
std::uint64_t trialSeed(std::uint64_t runSeed, int stage, int generation, int trial);
std::uint64_t breedSeed(std::uint64_t runSeed, int stage, int generation);
std::uint64_t initSeed(std::uint64_t runSeed, int stage);
std::uint64_t retestSeed(std::uint64_t runSeed, int stage, int retest, int trial);

/// A trial placement of every task the job will run (each stage's, each re-test's), with the seed of its first
/// trial in run 0, so a world without room is refused before a job writes anything. Throws common::Error naming
/// the stage or re-test and what could not be placed ("stages[1] 'avoidance'.task: world placement: could not
/// place 1000 obstacles ...").
void checkPlacements(const ExperimentConfig& experiment);

}  // namespace evolution
