// apps/replay/options.cpp: the command line of replay (Boost.Program_options), checked before any work.
#include "options.h"

#include <sstream>

#include <boost/program_options.hpp>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"

namespace replay {

namespace {

namespace po = boost::program_options;

bool endsWith(const std::string& text, const std::string& suffix)
{
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

RenderFormat renderFormatOf(const std::string& path)
{
    if (endsWith(path, ".png")) return RenderFormat::Png;
    if (endsWith(path, ".svg")) return RenderFormat::Svg;
    if (endsWith(path, ".gif")) return RenderFormat::Gif;
    throw common::Error("--render " + path + ": expected a file name ending in .png, .svg or .gif");
}

void checkRange(const char* flag, long long value, long long lo, long long hi)
{
    if (value < lo || value > hi) {
        std::ostringstream message;
        message << flag << " " << value << ": expected " << lo << ".." << hi;
        throw common::Error(message.str());
    }
}

}  // namespace

Options parseOptions(int argc, const char* const* argv)
{
    Options options;
    po::options_description visible(
        "Usage: replay FILE.json [options]\n"
        "       replay --reference NAME [--task phototaxis|learning] [options]\n"
        "Re-runs a saved controller on the trials it was scored on and checks its fitness bit for bit;\n"
        "with --task/--trials/--seed/--obstacles, runs it on new trials instead.\n"
        "Exit status: 0 reproduced (or new trials), 1 not reproduced, 2 bad input.\nOptions");
    int obstacles = 0;
    int trials = 0;
    std::uint64_t seed = 0;
    std::string task;
    std::string layout;
    visible.add_options()("help,h", "show this help")("version", cli::kVersionHelp)(
        "reference", po::value<std::string>(&options.reference)->value_name("NAME"),
        "a reference controller instead of FILE.json: stationary, random, follower, follower-avoid, learner (the "
        "latch), ideal-learner, oracle, follower-skirt, searcher, searcher-avoid, searcher-skirt")(
        "task", po::value<std::string>(&task)->value_name("KIND"), "new trials of this task: phototaxis or learning")(
        "obstacles", po::value<int>(&obstacles)->value_name("N"),
        "obstacles in the new trials (default: 0 for phototaxis, 10 for learning)")(
        "trials", po::value<int>(&trials)->value_name("N"), "number of new trials (default 5)")(
        "seed", cli::seedValue("--seed", &seed), "seed of the new trials: trial t uses deriveSeed({S, t}) (default 1)")(
        "layout", po::value<std::string>(&layout)->value_name("NAME"),
        "paper layout of --reference random (default: by task)")(
        "lesion", po::value<std::vector<std::string>>(&options.lesion)->value_name("LAYER"),
        "disable a layer by name (repeatable)")("world", po::value<std::string>()->value_name("NAME|FILE"),
                                                "world profile NAME (compiled in) or profile FILE instead of the "
                                                "controller's world (default for --reference: spec-v2)")(
        "set", po::value<std::vector<std::string>>(&options.settings)->value_name("world.KEY=VALUE")->composing(),
        "world.KEY=VALUE over the world, e.g. world.haltSteps=50 (repeatable)")(
        "json", po::bool_switch(&options.json), "print a machine-readable summary on stdout")(
        "trace", po::value<std::string>(&options.tracePath)->value_name("FILE"),
        "write one CSV row per step of the traced trial")("trace-trial",
                                                          po::value<int>(&options.traceTrial)->value_name("K"),
                                                          "which trial --trace and --render show, 0-based (default 0)")(
        "render", po::value<std::string>(&options.renderPath)->value_name("FILE"),
        "draw the traced trial: FILE.png, FILE.svg or FILE.gif")(
        "size", po::value<int>(&options.size)->value_name("PX"),
        "rendered image width and height in pixels (default 600)");
    po::options_description hidden;
    hidden.add_options()("controller", po::value<std::vector<std::string>>()->value_name("FILE"), "");
    po::options_description all;
    all.add(visible).add(hidden);
    po::positional_options_description positional;
    positional.add("controller", -1);

    po::variables_map vm;
    try {
        cli::store(argc, argv, all, vm, positional);
        po::notify(vm);
    } catch (const po::error& e) {
        throw common::Error(e.what());
    }
    if (vm.count("version")) {
        options.version = true;
        return options;
    }
    if (vm.count("help")) {
        std::ostringstream text;
        text << visible;
        options.help = true;
        options.usage = text.str();
        return options;
    }
    if (vm.count("controller")) {
        const auto& files = vm["controller"].as<std::vector<std::string>>();
        if (files.size() > 1) throw common::Error("expected one FILE.json, got " + std::to_string(files.size()));
        options.controllerPath = files.front();
    }
    if (options.controllerPath.empty() == options.reference.empty())
        throw common::Error("expected either FILE.json or --reference NAME (see --help)");
    if (vm.count("task")) {
        if (task != "phototaxis" && task != "learning")
            throw common::Error("--task " + task + ": expected phototaxis or learning");
        options.task = task;
    }
    if (vm.count("obstacles")) {
        checkRange("--obstacles", obstacles, 0, 1000);
        options.obstacles = obstacles;
    }
    if (vm.count("trials")) {
        checkRange("--trials", trials, 1, 1000000);
        options.trials = trials;
    }
    if (vm.count("seed")) options.seed = seed;
    if (vm.count("world")) options.world = vm["world"].as<std::string>();
    if (vm.count("layout")) {
        if (options.reference != "random") throw common::Error("--layout " + layout + ": only for --reference random");
        options.layout = layout;
    }
    checkRange("--size", options.size, 16, 8192);
    checkRange("--trace-trial", options.traceTrial, 0, 1000000 - 1);
    // Without them it would pick a trial nothing shows, and the run would look as if it had done what was asked.
    if (vm.count("trace-trial") && options.tracePath.empty() && options.renderPath.empty())
        throw common::Error("--trace-trial " + std::to_string(options.traceTrial) +
                            ": needs --trace FILE.csv or --render FILE (it picks the trial they show)");
    if (!options.renderPath.empty()) options.renderFormat = renderFormatOf(options.renderPath);
    return options;
}

}  // namespace replay
