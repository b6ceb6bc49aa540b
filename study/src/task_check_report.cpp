// study/src/task_check_report.cpp: the task check as JSON (analyze task --json) and as the text analyze task prints,
// apart from the measuring of task_check.cpp.
#include "study/task_check.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "storage/world_file.h"

namespace study {

using evolution::TaskKind;

namespace {

// NaN and infinities have no JSON form; they become null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json toJson(const ControllerScore& s)
{
    return {{"name", s.name},
            {"role", s.role},
            {"trials", s.trials},
            {"mean", s.mean},
            {"worstOf5", s.worstOf5},
            {"noiseWorstOf5", s.noiseWorstOf5},
            {"noiseMean", s.noiseMean},
            {"collisions", s.collisions},
            {"blindCollisions", s.blindCollisions},
            {"rightTouches", s.rightTouches},
            {"wrongTouches", s.wrongTouches},
            {"noTouchShare", s.noTouchShare},
            {"flippedShare", s.flippedShare}};
}

nlohmann::json toJson(const TaskCheck& check)
{
    const TaskCheckOptions& o = check.options;
    nlohmann::json out;
    out["format"] = "layered-evolution-task-check";
    out["version"] = 1;
    out["experiment"] = check.experiment;
    out["world"] = storage::toJson(check.world);
    out["options"] = {{"trials", o.trials},
                      {"seed", o.seed},
                      {"trialSeeds", "deriveSeed({deriveSeed({seed, 1}), t}), t = 0..trials-1"},
                      {"randomGenomes", o.randomGenomes},
                      {"randomGenomeTrials", o.randomGenomeTrials},
                      {"evolvabilityGenomes", o.evolvabilityGenomes},
                      {"evolvabilityTrials", o.evolvabilityTrials},
                      {"layouts", o.placementLayouts},
                      {"mutants", o.mutants},
                      {"mutantTrials", o.mutantTrials},
                      {"photoMargin", o.photoMargin},
                      {"learnMargin", o.learnMargin}};
    out["stages"] = nlohmann::json::array();
    for (const StageCheck& s : check.stages) {
        nlohmann::json stage;
        stage["index"] = s.index;
        stage["name"] = s.name;
        stage["layout"] = s.layout;
        stage["task"] = {{"kind", evolution::toString(s.task.kind)},
                         {"steps", s.task.steps},
                         {"obstacles", s.task.obstacles},
                         {"targetAProbability", s.task.targetAProbability}};
        stage["role"] = toString(s.role);
        stage["newLayer"] = s.newLayer;
        stage["stationary"] = toJson(s.stationary);
        stage["random"] = toJson(s.random);
        stage["random"]["bestMean"] = number(s.randomBestMean);
        stage["ceilings"] = nlohmann::json::array();
        for (const ControllerScore& c : s.ceilings) stage["ceilings"].push_back(toJson(c));
        stage["room"] = {{"mean", number(s.room.mean)},
                         {"worstOf5", number(s.room.worstOf5)},
                         {"bestWithMean", s.room.bestWithMean},
                         {"bestWithoutMean", s.room.bestWithoutMean},
                         {"bestWithWorstOf5", s.room.bestWithWorstOf5},
                         {"bestWithoutWorstOf5", s.room.bestWithoutWorstOf5}};
        const Evolvability& e = s.evolvability;
        stage["evolvability"] = {{"aggregation", e.aggregation},
                                 {"margin", e.margin},
                                 {"baseline", e.baseline},
                                 {"randomGenomes", e.randomGenomes},
                                 {"randomTrials", e.randomTrials},
                                 {"randomBeatShare", e.randomBeatShare},
                                 {"randomBestGain", number(e.randomBestGain)},
                                 {"handBuiltGain", number(e.handBuiltGain)},
                                 {"selectionNoise", number(e.selectionNoise)}};
        if (e.evolved)
            stage["evolvability"]["evolved"] = {{"file", e.evolvedSource},
                                                {"retest", e.evolvedRetest},
                                                {"noise", e.evolvedNoise},
                                                {"mutants", e.mutants},
                                                {"improveShare", e.mutantImproveShare},
                                                {"worseShare", e.mutantWorseShare}};
        out["stages"].push_back(stage);
    }
    const sim::PlacementStress& p = check.placement;
    out["placement"] = {{"layouts", p.layouts},
                        {"relocations", p.relocations},
                        {"layoutRetries", p.layoutRetries},
                        {"relocationRetries", p.relocationRetries},
                        {"relocationFallbacks", p.relocationFallbacks},
                        {"failures", p.failures}};
    out["criteria"] = nlohmann::json::array();
    for (const Criterion& c : check.criteria)
        out["criteria"].push_back({{"id", c.id},
                                   {"text", c.text},
                                   {"measured", number(c.measured)},
                                   {"threshold", c.threshold},
                                   {"applicable", c.applicable},
                                   {"pass", c.pass}});
    out["pass"] = criteriaPass(check.criteria);
    out["seconds"] = check.seconds;
    return out;
}

std::string formatTaskCheck(const TaskCheck& check)
{
    const TaskCheckOptions& o = check.options;
    std::ostringstream out;
    char line[512];
    out << "task check of experiment '" << check.experiment << "': " << o.trials
        << " trials per hand-built controller, trial t from deriveSeed({deriveSeed({" << o.seed << ", 1}), t}) (seed "
        << o.seed
        << ", as analyze report's reference scores), the same trials for every "
           "controller of a stage\n";
    for (const StageCheck& s : check.stages) {
        const bool learn = s.task.kind == TaskKind::Learning;
        out << "\nstage " << s.index << " '" << s.name << "': " << s.layout << " on "
            << evolution::toString(s.task.kind) << ", " << s.task.steps << " steps, " << s.task.obstacles
            << " obstacles; new layer: "
            << (s.newLayer.empty() ? std::string("the whole controller") : "'" + s.newLayer + "'") << "\n";
        std::snprintf(line, sizeof line, "  %-42s %8s %8s %7s %7s %7s", "controller", "mean", "worst5", "sd(w5)",
                      "coll", "blind");
        out << line;
        if (learn) {
            std::snprintf(line, sizeof line, " %6s %6s %7s %7s", "right", "wrong", "no-tch", "flipA");
            out << line;
        }
        out << "\n";
        const auto row = [&](const ControllerScore& c) {
            std::snprintf(line, sizeof line, "  %-42s %8.3f %8.3f %7.3f %7.3f %7.3f", c.name.c_str(), c.mean,
                          c.worstOf5, c.noiseWorstOf5, c.collisions, c.blindCollisions);
            out << line;
            if (learn) {
                std::snprintf(line, sizeof line, " %6.2f %6.2f %6.1f%% %6.1f%%", c.rightTouches, c.wrongTouches,
                              100.0 * c.noTouchShare, 100.0 * c.flippedShare);
                out << line;
            }
            out << "\n";
        };
        row(s.stationary);
        row(s.random);
        for (const ControllerScore& c : s.ceilings) row(c);
        std::snprintf(line, sizeof line, "  room for %s: mean %+.3f (%s - %s), worst-of-5 %+.3f (%s - %s)\n",
                      s.newLayer.empty() ? "the controller" : ("'" + s.newLayer + "'").c_str(), s.room.mean,
                      s.room.bestWithMean.c_str(), s.room.bestWithoutMean.c_str(), s.room.worstOf5,
                      s.room.bestWithWorstOf5.c_str(), s.room.bestWithoutWorstOf5.c_str());
        out << line;
        const Evolvability& e = s.evolvability;
        std::snprintf(
            line, sizeof line,
            "  evolvability (selection by %s of 5, margin %g): %.0f%% of %d random new layers beat '%s' on the "
            "same %d trials (best %+.3f); hand-built gain %+.3f vs selection noise %.3f\n",
            e.aggregation == "min" ? "the worst" : "the mean", e.margin, 100.0 * e.randomBeatShare, e.randomGenomes,
            e.baseline.c_str(), e.randomTrials, e.randomBestGain, e.handBuiltGain, e.selectionNoise);
        out << line;
        if (e.evolved) {
            std::snprintf(line, sizeof line,
                          "  evolved (%s): re-test %.3f over %d trials (noise %.3f); of %d single mutations %.0f%% "
                          "improve it by more than %g, %.0f%% are worse\n",
                          e.evolvedSource.c_str(), e.evolvedRetest, o.mutantTrials, e.evolvedNoise, e.mutants,
                          100.0 * e.mutantImproveShare, e.margin, 100.0 * e.mutantWorseShare);
            out << line;
        }
    }
    out << "\n(worst5: the mean over groups of 5 trials of the group's worst; sd(w5): its spread over the groups, the "
           "selection noise; coll: collisions per trial; blind: of those, begun with all three IR readings 0; right, "
           "wrong: touches per trial; no-tch: trials without a touch; flipA: target-A trials whose first touch is B)\n";
    const sim::PlacementStress& p = check.placement;
    out << "\nplacement (sim::placementStress: corners, centre, against each obstacle, on each light, chains of 8): "
        << p.failures << " failures in " << p.layouts << " layouts and " << p.relocations
        << " relocations; first draws retried: " << p.layoutRetries << " layouts (redrawn), " << p.relocationRetries
        << " relocations (robot distance relaxed), " << p.relocationFallbacks << " kept the first pair\n";
    out << "\ncriteria of SPEC 4.4 (this is one seed; the criteria ask for three seeds of 500 trials):\n";
    for (const Criterion& c : check.criteria) {
        std::snprintf(line, sizeof line, "  %-4s (%s) %s: measured %+.3f\n",
                      !c.applicable ? "n/a"
                          : c.pass  ? "PASS"
                                    : "FAIL",
                      c.id.c_str(), c.text.c_str(), c.measured);
        out << line;
    }
    std::snprintf(line, sizeof line, "%s; %.1f s\n",
                  criteriaPass(check.criteria) ? "all applicable criteria pass" : "some criteria fail", check.seconds);
    out << line;
    return out.str();
}

}  // namespace study
