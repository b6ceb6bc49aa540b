// apps/analyze/main.cpp: the reproduction's analysis: `analyze report`, `analyze complete DIR`,
// `analyze best-learner DIR`, `analyze study-plan FILE`, the task check `analyze task` (task_command.cpp), and
// `analyze world` (a world profile and its placement stress count). All logic is in study/, storage/ and sim/.
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include <nlohmann/json.hpp>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"
#include "flags.h"
#include "sim/placement_stress.h"
#include "storage/json_text.h"
#include "storage/world_file.h"
#include "storage/world_profile.h"
#include "study/folder_comparison.h"
#include "study/reproduction_report.h"
#include "study/stage_diagnostics.h"
#include "study/study_folder.h"
#include "study/study_plan.h"
#include "task_command.h"

namespace {

namespace po = boost::program_options;

const char* kUsage =
    "usage: analyze report --study DIR --docs DIR --plan FILE [--traces DIR --learner FILE] [--trials N]\n"
    "                      [--random-genomes N] [--diagnostic-trials N] [--seed S] [--threads N] [--wall-seconds X]\n"
    "       analyze study-plan FILE --out DIR [--tiny] [--no-sensitivity]\n"
    "                                 print the study plan's jobs and traces for scripts/reproduce.sh, one a line\n"
    "       analyze complete [--no-plot] DIR\n"
    "                                 exit 0 if the evolve output folder DIR has finished: its runs, report.html\n"
    "                                 and figures/ (not with --no-plot: a job run so); else 1, saying why on stderr\n"
    "       analyze best-learner DIR  print the stage-2-best.json of the layered run with the best LEARN re-test\n"
    "       analyze task --experiment NAME | --config FILE [--set K=V ...] [--evolved FILE] [--json] ...\n"
    "                                 is the task well-posed? (analyze task --help)\n"
    "       analyze reference-search --experiment NAME [--set K=V ...] [--trials N] [--seed S]\n"
    "                                 the search behind the searching and skirting references\n"
    "       analyze stages DIR [--trials N] [--seed S] [--threads N] [--json] [--reliability N [--truth-trials N]]\n"
    "                                 per run: convergence, gate use and distance from the hand-built layer\n"
    "       analyze compare DIR DIR [--metric NAME]... [--json]\n"
    "                                 two finished jobs' last stages per metric: medians and the Mann-Whitney U test\n"
    "       analyze world [--world NAME|FILE] [--set world.KEY=VALUE]... [--layouts N] [--seed S]\n"
    "                                 print the resolved world and its placement stress count (JSON)\n"
    "       analyze --version         print the version and the git commit this build was made from\n";

int report(int argc, const char* const* argv)
{
    study::ReproductionReportOptions options;
    std::uint64_t seed = 0;
    po::options_description flags("analyze report");
    flags.add_options()("help,h", "this text")("study",
                                               po::value<std::string>(&options.study)->value_name("DIR")->required(),
                                               "scripts/reproduce.sh's --out folder")(
        "docs", po::value<std::string>(&options.docs)->value_name("DIR")->required(),
        "where results.md, results.json, data/, figures/ go")(
        "plan", po::value<std::string>(&options.plan)->value_name("FILE")->required(),
        "the study plan (assets/studies/reproduction.json)")("traces",
                                                             po::value<std::string>(&options.traces)->value_name("DIR"),
                                                             "folder of replay --trace CSVs of --learner")(
        "learner", po::value<std::string>(&options.learner)->value_name("FILE"),
        "the traced controller file")("trials", po::value<int>(&options.trials)->value_name("N"),
                                      "fresh trials per reference controller (default 500)")(
        "random-genomes", po::value<int>(&options.randomGenomes)->value_name("N"),
        "random genomes per chance level (default 20)")("diagnostic-trials",
                                                        po::value<int>(&options.diagnosticTrials)->value_name("N"),
                                                        "trials of the ideal-learner diagnostic (default 500)")(
        "seed", cli::seedValue("--seed", &seed), "seed of the reference trials (default: the plan's referenceSeed)")(
        "threads", po::value<int>(&options.threads)->value_name("N"),
        "worker threads (default 1)")("wall-seconds", po::value<double>(&options.wallSeconds)->value_name("X"),
                                      "the script's elapsed time, recorded as given");
    po::variables_map vm;
    if (analyze::parseFlags(flags, argc, argv, vm, "report")) {
        std::printf("%s", kUsage);
        return 0;
    }
    if (vm.count("seed")) options.seed = seed;
    if (options.threads < 1 || options.threads > 1024)
        throw common::Error("--threads " + std::to_string(options.threads) + ": expected 1..1024");
    if (options.traces.empty() != options.learner.empty())
        throw common::Error("--traces and --learner go together (the traces are of the learner)");
    std::printf("%s\n", study::writeReproductionReport(options).c_str());
    return 0;
}

int studyPlan(int argc, const char* const* argv)
{
    std::string file;
    std::string out;
    po::options_description flags("analyze study-plan");
    flags.add_options()("help,h", "this text")("file", po::value<std::string>(&file)->value_name("FILE")->required(),
                                               "the study plan")(
        "out", po::value<std::string>(&out)->value_name("DIR")->required(), "scripts/reproduce.sh's --out folder")(
        "tiny", "only the plan's tinyVariants sensitivity variants")("no-sensitivity", "no sensitivity jobs");
    po::positional_options_description positional;
    positional.add("file", 1);
    po::variables_map vm;
    if (analyze::parseFlags(flags, argc, argv, vm, "study-plan", positional)) {
        std::printf("%s", kUsage);
        return 0;
    }
    const study::StudyPlan plan = study::loadStudyPlan(file);
    std::printf("%s", study::studyPlanLines(plan, out, vm.count("tiny") > 0, vm.count("no-sensitivity") == 0).c_str());
    return 0;
}

/// `analyze stages DIR`: per run of a finished folder, why each layered stage did or did not take its room.
int stages(int argc, const char* const* argv)
{
    std::string dir;
    int trials = 100;
    std::uint64_t seed = 2026;
    int threads = 1;
    int reliability = 0;
    int truthTrials = 50;
    po::options_description flags("analyze stages");
    flags.add_options()("help,h", "this text")("dir", po::value<std::string>(&dir)->value_name("DIR")->required(),
                                               "a finished evolve output folder")(
        "trials", po::value<int>(&trials)->value_name("N"), "fresh trials per run and stage (default 100)")(
        "seed", cli::seedValue("--seed", &seed), "trial t of stage s from deriveSeed({S, s, t}) (default 2026)")(
        "threads", po::value<int>(&threads)->value_name("N"),
        "worker threads, one run each (default 1)")("json", "print JSON instead of the tables")(
        "reliability", po::value<int>(&reliability)->value_name("N"),
        "also the selection reliability at generation 0: N random new layers per run and stage (default 0: none)")(
        "truth-trials", po::value<int>(&truthTrials)->value_name("N"),
        "with --reliability: trials of the many-trial truth (default 50)");
    po::positional_options_description positional;
    positional.add("dir", 1);
    po::variables_map vm;
    if (analyze::parseFlags(flags, argc, argv, vm, "stages", positional)) {
        std::printf("%s", kUsage);
        return 0;
    }
    if (trials < 5 || trials > 1000000)
        throw common::Error("--trials " + std::to_string(trials) + ": expected 5..1000000");
    if (threads < 1 || threads > 1024)
        throw common::Error("--threads " + std::to_string(threads) + ": expected 1..1024");
    if (reliability < 0 || reliability > 100000)
        throw common::Error("--reliability " + std::to_string(reliability) + ": expected 0..100000");
    if (reliability == 1) throw common::Error("--reliability 1: expected 0 or at least 2 (a rank correlation)");
    if (truthTrials < 1 || truthTrials > 1000000)
        throw common::Error("--truth-trials " + std::to_string(truthTrials) + ": expected 1..1000000");
    const study::StudyFolder folder = study::loadStudyFolder(dir);
    const std::vector<study::StageDiagnostics> result = study::diagnoseStages(folder, trials, seed, threads);
    std::vector<study::StageReliability> reliable;
    if (reliability > 0) reliable = study::selectionReliability(folder, reliability, truthTrials, seed, threads);
    if (vm.count("json")) {
        // With --reliability the document gains a level: {"stages": [...], "reliability": [...]}.
        const nlohmann::json doc = reliability > 0
            ? nlohmann::json{{"stages", study::toJson(result)}, {"reliability", study::toJson(reliable)}}
            : study::toJson(result);
        std::printf("%s\n", storage::dumpReadable(doc).c_str());
    } else {
        std::printf("%s", study::formatStageDiagnostics(result).c_str());
        if (reliability > 0) std::printf("%s", study::formatSelectionReliability(reliable).c_str());
    }
    return 0;
}

/// `analyze compare A B`: the last stages of two finished folders, metric by metric, with the rank test.
int compare(int argc, const char* const* argv)
{
    std::vector<std::string> dirs;
    std::vector<std::string> metrics;
    po::options_description flags("analyze compare");
    flags.add_options()("help,h",
                        "this text")("dir", po::value<std::vector<std::string>>(&dirs)->value_name("DIR")->required(),
                                     "two finished evolve output folders")(
        "metric", po::value<std::vector<std::string>>(&metrics)->value_name("NAME")->composing(),
        "a summary.json metric of both last stages, e.g. retest.learning.mean (repeatable; default: every shared one)")(
        "json", "print JSON instead of the Markdown table");
    po::positional_options_description positional;
    positional.add("dir", 2);
    po::variables_map vm;
    if (analyze::parseFlags(flags, argc, argv, vm, "compare", positional)) {
        std::printf("%s", kUsage);
        return 0;
    }
    if (dirs.size() != 2) throw common::Error("compare: expected two folders, got " + std::to_string(dirs.size()));
    const study::FolderComparison c =
        study::compareFolders(study::loadStudyFolder(dirs[0]), study::loadStudyFolder(dirs[1]), metrics);
    if (vm.count("json")) {
        nlohmann::json out = {
            {"a", c.a}, {"b", c.b}, {"stageA", c.stageA}, {"stageB", c.stageB}, {"metrics", nlohmann::json::array()}};
        for (const study::MetricComparison& m : c.metrics)
            out["metrics"].push_back({{"metric", m.metric},
                                      {"a", m.a},
                                      {"b", m.b},
                                      {"U", m.test.statistic},
                                      {"p", m.test.pValue},
                                      {"exact", m.test.exact}});
        std::printf("%s\n", storage::dumpReadable(out).c_str());
    } else {
        std::printf("%s", study::formatFolderComparison(c).c_str());
    }
    return 0;
}

/// `analyze world`: the world a --world (and --set world.*) resolves to, and sim::placementStress over it.
int world(int argc, const char* const* argv)
{
    std::string name = storage::kDefaultWorldProfile;
    std::vector<std::string> settings;
    long long layouts = 100000;
    std::uint64_t seed = 1;
    po::options_description flags("analyze world");
    flags.add_options()("help,h", "this text")(
        "world", po::value<std::string>(&name)->value_name("NAME|FILE"),
        "world profile NAME (compiled in) or profile FILE (default: the presets' default, calibrated)")(
        "set", po::value<std::vector<std::string>>(&settings)->value_name("world.KEY=VALUE")->composing(),
        "world.KEY=VALUE over it (repeatable)")("layouts", po::value<long long>(&layouts)->value_name("N"),
                                                "layouts of the placement stress count (default 100000)")(
        "seed", cli::seedValue("--seed", &seed), "seed of the layouts: layout i uses deriveSeed({S, i}) (default 1)");
    po::variables_map vm;
    if (analyze::parseFlags(flags, argc, argv, vm, "world")) {
        std::printf("%s", kUsage);
        return 0;
    }
    if (layouts < 0 || layouts > 100000000)
        throw common::Error("--layouts " + std::to_string(layouts) + ": expected 0..100000000");
    storage::ResolvedWorld resolved = storage::resolveWorld(name);
    resolved.world = storage::applyWorldSettings(resolved.world, settings);
    const sim::PlacementStress stress = sim::placementStress(resolved.world, layouts, seed);
    const nlohmann::json out{{"worldProfile", resolved.profile},
                             {"settings", settings},
                             {"world", storage::toJson(resolved.world)},
                             {"placement",
                              {{"seed", seed},
                               {"layouts", stress.layouts},
                               {"relocations", stress.relocations},
                               {"layoutRetries", stress.layoutRetries},
                               {"relocationRetries", stress.relocationRetries},
                               {"relocationFallbacks", stress.relocationFallbacks},
                               {"failures", stress.failures},
                               {"firstDrawFailures", stress.firstDrawFailures()}}}};
    std::printf("%s\n", storage::dumpReadable(out).c_str());
    return 0;
}

int run(int argc, char** argv)
{
    const std::string command = argc > 1 ? argv[1] : "";
    if (command == "-h" || command == "--help") {
        std::printf("%s", kUsage);
        return 0;
    }
    if (command == "--version") {
        std::printf("%s", cli::versionText("analyze").c_str());
        return 0;
    }
    if (command == "report") return report(argc - 1, argv + 1);
    if (command == "study-plan") return studyPlan(argc - 1, argv + 1);
    if (command == "world") return world(argc - 1, argv + 1);
    if (command == "task") return analyze::taskCommand(argc - 1, argv + 1);
    if (command == "stages") return stages(argc - 1, argv + 1);
    if (command == "compare") return compare(argc - 1, argv + 1);
    if (command == "reference-search") return analyze::referenceSearchCommand(argc - 1, argv + 1);
    if (command == "complete") {
        const bool figures = !(argc == 4 && std::string(argv[2]) == "--no-plot");
        if (argc != (figures ? 3 : 4))
            throw common::Error("complete: expected one folder (analyze complete [--no-plot] DIR)");
        // Why not, on stderr: a script that keeps complete folders can say why it resumes one.
        const std::string why = study::unfinishedFolder(argv[argc - 1], figures);
        if (why.empty()) return 0;
        std::fprintf(stderr, "analyze complete: %s\n", why.c_str());
        return 1;
    }
    if (command == "best-learner") {
        if (argc != 3) throw common::Error(command + ": expected one folder (analyze " + command + " DIR)");
        std::printf("%s\n", study::bestLearnerFile(argv[2]).c_str());
        return 0;
    }
    throw common::Error(command.empty() ? "expected a command: report, study-plan, task, stages, compare, "
                                          "reference-search, world, complete or best-learner "
                                          "(see --help)"
                                        : "unknown command '" + command +
                                "': expected report, study-plan, task, stages, compare, reference-search, world, "
                                "complete or best-learner");
}

int mainBody(int argc, char** argv)
{
    try {
        return run(argc, argv);
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("analyze");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "analyze: %s\n", e.what());
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("analyze", mainBody(argc, argv)); }
