// study/study_conditions.h: a study as conditions (issue 26): the plan file `study run` reads (format
// "layered-evolution-study", docs/REFERENCE.md), expanded into jobs, and the study folder's study.json.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace study {

/// The `format` value of a study plan, and the study.json a study folder holds.
inline constexpr const char* kStudyFormat = "layered-evolution-study";
inline constexpr const char* kStudyFolderFormat = "layered-evolution-study-folder";

/// One condition of a plan: an experiment (preset name or file) with its --set overrides.
struct StudyCondition {
    std::string label;
    std::string experiment;         ///< a preset name, or a file path (made absolute against the plan's folder)
    bool experimentIsFile = false;  ///< whether `experiment` is a file (evolve --config) rather than a preset
    std::vector<std::string> sets;  ///< --set KEY=VALUE texts, in order
    std::string folder;             ///< the job folder under the study folder; empty: the label made file-safe
    std::string forkFrom;           ///< an earlier condition's label whose finished job it forks (evolve --fork-from)
    std::optional<int> runs;        ///< this condition's runs, above the plan's
};

/// One job of a study: a condition, crossed with one combination of the grid.
struct StudyJob {
    std::string label;      ///< "<condition label>[ key=value...]"
    std::string folder;     ///< relative to the study folder
    std::string condition;  ///< its condition's label
    std::string experiment;
    bool experimentIsFile = false;
    std::vector<std::string> sets;  ///< the condition's, then the grid's, then the command line's
    std::vector<std::pair<std::string, std::string>> grid;  ///< the grid values it was given (full key, value)
    std::vector<std::string> flags;  ///< evolve's flags for a new job, less --out, --threads and --fork-from
    std::string forkFrom;            ///< the label of the job it forks, or empty
};

/// A plan, resolved: what study.json records.
struct Study {
    std::string name;
    std::string description;
    std::string world;  ///< --world for every job, or empty
    std::optional<int> runs;
    std::optional<std::uint64_t> seed;
    std::string control;  ///< a condition's label, or empty
    std::vector<StudyCondition> conditions;
    std::vector<std::pair<std::string, std::vector<std::string>>> grid;  ///< key (sorted), values (in the file's order)
    std::vector<std::string> extraFlags;  ///< evolve flags every job gets after its own (study run --set, --runs, ...)
    std::vector<StudyJob> jobs;           ///< in the order they are listed and started
    /// Flags of how every job runs that change no result (--no-plot, --no-report): recorded so a resume runs so too.
    std::vector<std::string> runFlags;
};

/// Parses a study plan: the "layered-evolution-study" format, or the reproduction's older shape
/// (assets/studies/*.json: main and sensitivity jobs, converted by studyFromReproductionPlan). `source` names the
/// file in errors ("SOURCE: key.path: what was expected"); `planFolder` is where relative experiment files are.
/// Every check that needs no experiment is made here: unknown keys, types, empty or duplicate labels (also after
/// crossing, also as folders), an empty grid or grid list, a control or forkFrom that is no condition, a folder
/// that is not a relative path of plain names (none "logs" or "study.json" at the top, the study's own).
Study parseStudy(const std::string& text, const std::string& source, const std::string& planFolder = ".");

/// Reads PATH (a user file: size-limited, a folder refused) and parses it.
Study loadStudy(const std::string& path);

/// What of the reproduction's plan to run (scripts/reproduce.sh's --tiny and --no-sensitivity).
struct ReproductionSelection {
    bool sensitivity = true;
    bool tiny = false;                   ///< only the plan's first tinyVariants variants
    std::optional<int> sensitivityRuns;  ///< the sensitivity jobs' runs (reproduce.sh --sensitivity-runs)
};

/// The reproduction's plan (study/study_plan.h) as a study: main jobs labelled by their folder into main/<folder>,
/// sensitivity jobs "<preset>-<label>" into sensitivity/<preset>-<label>, E6b's job forking E6a's.
Study studyFromReproductionPlan(const std::string& text, const std::string& source, ReproductionSelection selection);

/// Expands conditions × grid into `study.jobs` (again, after extraFlags changed).
void expandJobs(Study& study);

/// A label made file-safe: letters, digits, '.', '-' and '_' kept, every other run of characters one '_'
/// ("E5 trials=5" -> "E5_trials_5"); never empty, never "." or "..".
std::string fileSafe(const std::string& label);

/// study.json: the plan as resolved (every job's label, folder, experiment, sets, flags) and the control.
nlohmann::json studyJson(const Study& study);
/// Reads a study.json (written by studyJson) back; errors name `source` and the key path.
Study studyFromJson(const std::string& text, const std::string& source);

}  // namespace study
