// study/fitness_plot.h: the paper's figure style from an output folder, drawn by gnuplot.
#pragma once

#include <string>
#include <vector>

namespace study {

/// What plotFitness did.
struct PlotResult {
    bool plotted = false;            ///< false: skipped (no gnuplot) or failed; `message` says why
    /// gnuplot ran and failed, or wrote an incomplete figure (a full disk), or a figure could not be written:
    /// no figure was installed (any earlier one stays) and no temporary is left; `message` says why. An error
    /// for the caller (non-zero exit), unlike a missing gnuplot.
    bool failed = false;
    std::string message;             ///< one line for the user
    std::vector<std::string> files;  ///< every file written (figures, .dat, .gp)
};

/// Reads DIR/manifest.json (titles) and DIR/run-*/generations.csv, and writes DIR/figures/fitness.png and
/// fitness.svg: per stage one panel with the best and the mean population fitness per generation averaged
/// over runs, each with a min-max band across runs, plus the fitness-stage-<k>.dat and fitness.gp used.
/// gnuplot's exit status and both figures are checked (a PNG ends with its IEND chunk, an SVG with </svg>)
/// before each is written atomically (storage/atomic_file.h). Throws common::Error if the folder holds no
/// generations.csv or one is malformed, or the .dat or .gp cannot be written; a missing gnuplot is not an error
/// (plotted = false and `message` says so); a failed one sets `failed`.
PlotResult plotFitness(const std::string& dir);

} // namespace study
