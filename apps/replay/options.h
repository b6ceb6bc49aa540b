// apps/replay/options.h: replay's command line, parsed strictly into one struct (Boost.Program_options).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace replay {

/// Image formats --render can write, chosen by the file's extension.
enum class RenderFormat {
    Png,
    Svg,
    Gif
};

/// Everything replay was asked to do. Optional fields are "not given on the command line".
struct Options {
    std::string controllerPath;         ///< FILE.json written by evolve (empty with --reference)
    std::string reference;              ///< a reference controller name (empty with FILE.json)
    std::optional<std::string> task;    ///< --task phototaxis|learning: new trials of this task
    std::optional<int> obstacles;       ///< --obstacles N
    std::optional<int> trials;          ///< --trials N
    std::optional<std::uint64_t> seed;  ///< --seed S: new trial t has seed deriveSeed({S, t})
    std::optional<std::string> layout;  ///< --layout NAME: the random reference's paper layout
    std::vector<std::string> lesion;    ///< --lesion LAYER (repeatable)
    std::optional<std::string> world;   ///< --world NAME|FILE: replaces the file's (or the default) world
    std::vector<std::string> settings;  ///< --set world.KEY=VALUE (repeatable), over --world
    bool json = false;                  ///< --json: machine-readable summary on stdout
    std::string tracePath;              ///< --trace FILE.csv (empty: none)
    std::string renderPath;             ///< --render FILE.png|.svg|.gif (empty: none)
    RenderFormat renderFormat = RenderFormat::Png;
    int traceTrial = 0;    ///< --trace-trial K, 0-based: the trial traced and rendered
    int size = 600;        ///< --size PX: rendered image width and height
    bool help = false;     ///< --help was given; `usage` holds the text
    bool version = false;  ///< --version was given
    std::string usage;

    /// New trials rather than the recorded ones (a task, trial count, seed or obstacle count was given).
    bool newTrials() const { return task || obstacles || trials || seed; }
};

/// Parses argv. Throws common::Error naming the flag and what was expected (unknown flag, bad value, FILE and
/// --reference both or neither, an unsupported --render extension, out-of-range numbers, --trace-trial
/// without --trace or --render).
Options parseOptions(int argc, const char* const* argv);

}  // namespace replay
