// evolution/src/experiment.cpp: validation and the seed hierarchy (a stage's wiring is stage_plan.cpp's).
#include "evolution/experiment.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "common/error.h"
#include "common/rng.h"
#include "evolution/stage_plan.h"

namespace evolution {

namespace {

// Seed-stream tags, so that the streams of one run never coincide.
constexpr std::uint64_t kTrialTag = 0x7472;
constexpr std::uint64_t kBreedTag = 0x6272;
constexpr std::uint64_t kInitTag = 0x696e;
constexpr std::uint64_t kRetestTag = 0x7274;

std::string stageLabel(const ExperimentConfig& experiment, int stageIndex)
{
    std::ostringstream label;
    label << "stages[" << stageIndex << "] '" << experiment.stages[static_cast<std::size_t>(stageIndex)].name << "'";
    return label.str();
}

bool hasLayer(const controller::ControllerLayout& layout, const std::string& name)
{
    return std::any_of(layout.layers.begin(), layout.layers.end(),
                       [&](const controller::LayerSpec& spec) { return spec.name == name; });
}

std::string layerNames(const controller::ControllerLayout& layout)
{
    std::string names;
    for (const controller::LayerSpec& spec : layout.layers) names += (names.empty() ? "" : ", ") + spec.name;
    return names;
}

bool isControl(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

// `text` in double quotes with control characters escaped, so an error message naming it stays one line.
std::string quoted(const std::string& text)
{
    constexpr std::size_t kShown = 60;  // a longer name is cut, so the message stays readable
    std::string out = "\"";
    for (char c : text.substr(0, kShown)) {
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (isControl(c)) {
            constexpr char kHex[] = "0123456789abcdef";
            out += "\\x";
            out += kHex[(static_cast<unsigned char>(c) >> 4) & 0xf];
            out += kHex[static_cast<unsigned char>(c) & 0xf];
        } else {
            out += c;
        }
    }
    return out + (text.size() > kShown ? "...\"" : "\"");
}

// A stage's or re-test's name is a field of generations.csv and summary.csv: no comma, quote or control
// character (line breaks), so a reader that splits on commas and lines gets it right too.
void checkFieldName(const std::string& field, const std::string& name)
{
    if (std::none_of(name.begin(), name.end(), [](char c) { return c == ',' || c == '"' || isControl(c); })) return;
    throw common::Error(field + " = " + quoted(name) +
                        ": expected a name without commas, double quotes or control characters (it is a CSV field)");
}

// The experiment's name becomes the default output folder (results/<name>-<time>): only [A-Za-z0-9._-],
// not starting with '.', so it can neither leave results/ ("../x") nor hide there (".x").
void checkFolderName(const std::string& field, const std::string& name)
{
    const bool safe = std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
            c == '-';
    });
    if (safe && (name.empty() || name[0] != '.')) return;
    throw common::Error(
        field + " = " + quoted(name) +
        ": expected letters, digits, '.', '_' and '-', not starting with '.' (it names the output folder)");
}

}  // namespace

Inherit parseInherit(const std::string& text)
{
    if (text == "none") return Inherit::None;
    if (text == "population") return Inherit::Population;
    if (text == "best") return Inherit::Best;
    throw common::Error("expected \"none\", \"population\" or \"best\", got \"" + text + "\"");
}

const char* toString(Inherit inherit)
{
    switch (inherit) {
    case Inherit::None: return "none";
    case Inherit::Population: return "population";
    case Inherit::Best: return "best";
    }
    return "none";
}

bool isStageController(const std::string& name) { return controller::isEmbeddedLayout(name); }

void ExperimentConfig::validate() const
{
    if (runs < 1 || runs > 100000) {
        throw common::Error("runs = " + std::to_string(runs) + ": expected 1..100000");
    }
    ga.validate();
    world.validate();
    plasticity.validate();
    if (stages.empty()) throw common::Error("stages: expected at least one stage");
    // Names first: the labels of the errors below quote them.
    checkFolderName("name", name);
    for (std::size_t s = 0; s < stages.size(); ++s) {
        const std::string field = "stages[" + std::to_string(s) + "]";
        checkFieldName(field + ".name", stages[s].name);
        for (std::size_t k = 0; k < stages[s].retests.size(); ++k)
            checkFieldName(field + ".retests[" + std::to_string(k) + "].name", stages[s].retests[k].name);
    }
    controller::ControllerLayout previous;  // the layout of stage s - 1, built once
    for (int s = 0; s < static_cast<int>(stages.size()); ++s) {
        const StageConfig& stage = stages[static_cast<std::size_t>(s)];
        const std::string label = stageLabel(*this, s);
        controller::ControllerLayout layout;
        StagePlan plan;  // what a run will wire, checked here
        try {
            if (stage.layout && stage.layout->name != stage.controller)
                throw common::Error("controller \"" + stage.controller + "\" is not its layout's name \"" +
                                    stage.layout->name + "\"");
            plan = planStage(*this, s);
            layout = plan.layout;
            stage.task.validate();
            for (const Retest& retest : stage.retests) {
                retest.task.validate();
                if (retest.trials < 1 || retest.trials > 1000000)
                    throw common::Error("retest '" + retest.name + "'.trials: expected 1..1000000");
            }
        } catch (const common::Error& e) {
            throw common::Error(label + ": " + e.what());
        }
        if (stage.generations < 1 || stage.generations > 1000000)
            throw common::Error(label + ".generations = " + std::to_string(stage.generations) +
                                ": expected 1..1000000");
        for (const std::string& layerName : stage.frozen) {
            if (!hasLayer(layout, layerName))
                throw common::Error(label + ".frozen: no layer named '" + layerName + "' in " + stage.controller +
                                    " (layers: " + layerNames(layout) + ")");
        }
        for (const Retest& retest : stage.retests) {
            for (const std::string& layerName : retest.lesion) {
                if (!hasLayer(layout, layerName))
                    throw common::Error(label + ".retests '" + retest.name + "'.lesion: no layer named '" + layerName +
                                        "' (layers: " + layerNames(layout) + ")");
            }
        }
        if (stage.connectionLayers && layout.connectionPairs.empty())
            throw common::Error(label + ".connectionLayers: " + stage.controller + " has no connection layers");
        if (stage.stopRule && (stage.stopRule->generations < 1 || stage.stopRule->generations > 1000000))
            throw common::Error(label + ".stopRule.generations: expected a whole number in [1, 1000000], got " +
                                std::to_string(stage.stopRule->generations));
        // A fitness is PHOTO's [0, 1] or LEARN's touches, at most one per step.
        if (stage.stopRule && !(std::abs(stage.stopRule->threshold) <= 1e6))
            throw common::Error(label + ".stopRule.threshold: expected a number in [-1e6, 1e6], got " +
                                std::to_string(stage.stopRule->threshold));
        if (stage.initialGateBias) {
            const double b = *stage.initialGateBias;
            if (!std::isfinite(b) || b < -controller::kMaxWeight || b > controller::kMaxWeight)
                throw common::Error(label + ".initialGateBias = " + std::to_string(b) + ": expected -2..2 (a weight)");
            const std::vector<controller::Subsumption>& gates = plan.freshGates;
            if (gates.empty())
                throw common::Error(label + ".initialGateBias: " + stage.controller +
                                    " has no gated layer that starts fresh in this stage");
            for (const controller::Subsumption& gate : gates) {
                const controller::LayerShape& shape = layout.layers[static_cast<std::size_t>(gate.layer)].shape;
                if (shape.hidden != 0 || !shape.bias || shape.kind != controller::SynapseKind::Fixed)
                    throw common::Error(label + ".initialGateBias: layer '" +
                                        layout.layers[static_cast<std::size_t>(gate.layer)].name +
                                        "' has hidden units, no bias or plastic synapses; expected a fixed layer "
                                        "with a bias input and no hidden units");
            }
        }
        if (s == 0 && stage.inherit != Inherit::None)
            throw common::Error(label + ".inherit: the first stage has nothing to inherit; expected \"none\"");
        if (s > 0 && stage.inherit == Inherit::Population && previous.layers != layout.layers)
            throw common::Error(label + ".inherit: \"population\" needs the previous stage's controller (" +
                                stages[static_cast<std::size_t>(s - 1)].controller + "), got " + stage.controller);
        previous = std::move(layout);
    }
    // retestAt: generation indices (0-based, as generations.csv numbers them) that every stage reaches.
    for (std::size_t i = 0; i < retestAt.size(); ++i) {
        const std::string key = "retestAt[" + std::to_string(i) + "] = " + std::to_string(retestAt[i]);
        if (retestAt[i] < 0) throw common::Error(key + ": expected a generation index >= 0");
        if (i > 0 && retestAt[i] <= retestAt[i - 1])
            throw common::Error(key + ": expected increasing generations, after " + std::to_string(retestAt[i - 1]));
        for (int s = 0; s < static_cast<int>(stages.size()); ++s) {
            const int generations = stages[static_cast<std::size_t>(s)].generations;
            if (retestAt[i] >= generations)
                throw common::Error(key + ": expected 0.." + std::to_string(generations - 1) + " (" +
                                    stageLabel(*this, s) + " has " + std::to_string(generations) +
                                    " generations, numbered from 0)");
        }
    }
}

std::uint64_t runSeed(std::uint64_t experimentSeed, int run)
{
    return common::deriveSeed({experimentSeed, static_cast<std::uint64_t>(run)});
}

std::uint64_t trialSeed(std::uint64_t seed, int stage, int generation, int trial)
{
    return common::deriveSeed({seed, kTrialTag, static_cast<std::uint64_t>(stage),
                               static_cast<std::uint64_t>(generation), static_cast<std::uint64_t>(trial)});
}

std::uint64_t breedSeed(std::uint64_t seed, int stage, int generation)
{
    return common::deriveSeed(
        {seed, kBreedTag, static_cast<std::uint64_t>(stage), static_cast<std::uint64_t>(generation)});
}

std::uint64_t initSeed(std::uint64_t seed, int stage)
{
    return common::deriveSeed({seed, kInitTag, static_cast<std::uint64_t>(stage)});
}

std::uint64_t retestSeed(std::uint64_t seed, int stage, int retest, int trial)
{
    return common::deriveSeed({seed, kRetestTag, static_cast<std::uint64_t>(stage), static_cast<std::uint64_t>(retest),
                               static_cast<std::uint64_t>(trial)});
}

void checkPlacements(const ExperimentConfig& experiment)
{
    const std::uint64_t seed = runSeed(experiment.seed, 0);
    for (int s = 0; s < static_cast<int>(experiment.stages.size()); ++s) {
        const StageConfig& stage = experiment.stages[static_cast<std::size_t>(s)];
        try {
            checkTrialPlacement(experiment.world, stage.task, trialSeed(seed, s, 0, 0));
        } catch (const common::Error& e) {
            throw common::Error(stageLabel(experiment, s) + ".task: " + e.what());
        }
        for (int k = 0; k < static_cast<int>(stage.retests.size()); ++k) {
            try {
                checkTrialPlacement(experiment.world, stage.retests[static_cast<std::size_t>(k)].task,
                                    retestSeed(seed, s, k, 0));
            } catch (const common::Error& e) {
                throw common::Error(stageLabel(experiment, s) + ".retests[" + std::to_string(k) + "] '" +
                                    stage.retests[static_cast<std::size_t>(k)].name + "'.task: " + e.what());
            }
        }
    }
}

}  // namespace evolution
