// report/comparison.h: the pure parts of a page that compares conditions: stages matched by name and task, Holm's
// correction, the "differs in" list of two experiment documents, and labels derived for folders given bare.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace report {

/// What identifies a stage across folders: its name and its task's kind ("learning", "phototaxis").
struct StageKey {
    std::string name;  ///< StageConfig::name
    std::string task;  ///< evolution::toString(TaskKind)
};

/// One stage as it appears across the compared folders.
struct MatchedStage {
    std::string name;          ///< the stage's name
    std::string task;          ///< its task's kind
    std::vector<int> stageOf;  ///< per folder, the index of its stage of this name and task (-1: it has none)

    /// How many folders have the stage (1: it is shown alone).
    int present() const;
};

/// Stages of every folder (`stages[f]`: folder f's stages in order) grouped by name and task, never by position:
/// folder f's stage k and folder g's stage j are one MatchedStage iff both name and task kind are equal. In order
/// of first appearance (folder 0's stages first, then stages only later folders have). A folder with two stages
/// of one key (an experiment may repeat a name) pairs its n-th with the others' n-th.
std::vector<MatchedStage> matchStages(const std::vector<std::vector<StageKey>>& stages);

/// Holm's step-down correction of a family of p-values, in their input order: sorted ascending, p_(i) is
/// multiplied by (m - i) for i = 0..m-1, made non-decreasing by a running maximum, and capped at 1. A NaN (a test
/// that could not be run) stays NaN and does not count in m.
std::vector<double> holmAdjust(const std::vector<double>& p);

/// One key whose value differs between two experiment documents.
struct Difference {
    std::string key;   ///< the key path as `--set` names it ("ga.mutationRate"); array elements with a "name" are
                       ///< named by it ("stages[learning].generations"), other arrays are one value
    std::string from;  ///< the control's value as JSON text ("0.02", "\"stop\""); "(none)" if it lacks the key
    std::string to;    ///< the other's value, likewise
};

/// Every leaf of two resolved experiment documents (manifest.json's "experiment": its ga, world, stages, ...) that
/// differs, in key order; "description" (prose, not configuration) is left out. A named element only one side has
/// is one difference, "(none)" against "(present)" ("stages[avoidance]"), not one per key inside it.
std::vector<Difference> differsIn(const nlohmann::json& control, const nlohmann::json& other);

/// The leaves differsIn compares: key path to JSON text; a named list element is also a leaf of its own,
/// "(present)".
std::vector<std::pair<std::string, std::string>> flattenExperiment(const nlohmann::json& experiment);

/// Labels for folders given without one: "name (id)" when that is unique among them; folders that share it add
/// what differs between them (short keys, the last path part: "layered (E5) mutationRate=0.1", at most three, "…"
/// for more); still equal labels add the folder's name ("[b]"), then its position. Always unique.
std::vector<std::string> derivedLabels(const std::vector<nlohmann::json>& experiments,
                                       const std::vector<std::string>& dirs);

}  // namespace report
