// study/fitness_plot.h: the paper's figure style from an output folder, drawn by gnuplot.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace study {

/// What plotFitness did.
struct PlotResult {
    bool plotted = false;  ///< false: skipped (no gnuplot) or failed; `message` says why
    /// gnuplot could not start, failed or was killed, or wrote an incomplete figure (a full disk), or the pair
    /// could not be renamed into place: no figure was installed (any earlier pair stays; `message` says
    /// otherwise in the one case it cannot) and no temporary is left; `message` says why. An error for the
    /// caller (non-zero exit), unlike a missing gnuplot.
    bool failed = false;
    /// The caller's stop request (PlotOptions::stopRequest) came while gnuplot ran: gnuplot was killed, its
    /// temporaries removed, nothing installed (any earlier figures stay). Not `failed`: the caller stops as it
    /// would for the signal.
    bool interrupted = false;
    int signal = 0;                  ///< interrupted: the stop request's value (the signal)
    std::string message;             ///< one line for the user
    std::vector<std::string> files;  ///< every file written (figures, .dat, .gp)
};

/// How plotFitness runs gnuplot.
struct PlotOptions {
    /// Polled while gnuplot runs; once non-zero (a signal handler stores SIGINT or SIGTERM) gnuplot's process
    /// group is killed and the result is `interrupted`. Null: never.
    const std::atomic<int>* stopRequest = nullptr;
};

/// `text` as a gnuplot single-quoted string holding only characters that mean nothing to gnuplot: letters,
/// digits, space, `-_.,:()[]+/#%=*!?~^{}|` and well-formed UTF-8 above U+009F; any other byte (quotes,
/// back-quotes, backslash, `@`, `$`, `;`, `<>&`, control characters, newlines) becomes '?'. Names from files
/// reach the script only through this, so no name from data is ever run as a command.
std::string gnuplotText(const std::string& text);

/// Reads DIR/manifest.json (titles) and DIR/run-*/generations.csv, and writes DIR/figures/fitness.png and
/// fitness.svg: per stage one panel with the best and the mean population fitness per generation averaged
/// over runs, each with a min-max band across runs, plus the fitness-stage-<k>.dat and fitness.gp used.
/// Names (stage names, the experiment's name, id and paperSection, the folder name) enter fitness.gp only
/// through gnuplotText. gnuplot runs without a shell, in its own process group, dying with the calling thread
/// (study/child_process.h). Its exit status and both figures are checked (a PNG ends with its IEND chunk, an
/// SVG with </svg>) and flushed, then both are renamed into place together: the pair is new or old (see
/// docs/RELIABILITY.md for the one exception). Throws common::Error if the folder holds no generations.csv or
/// one is malformed, or the .dat or .gp cannot be written; a missing gnuplot is not an error (plotted = false
/// and `message` says so); a failed one sets `failed`, an interrupted one `interrupted`.
PlotResult plotFitness(const std::string& dir, const PlotOptions& options = {});

}  // namespace study
