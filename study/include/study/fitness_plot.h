// study/fitness_plot.h: the paper's figure style from an output folder, drawn by gnuplot.
#pragma once

#include <string>
#include <vector>

namespace study {

/// What plotFitness did.
struct PlotResult {
    bool plotted = false;            ///< false: skipped (no gnuplot) or failed; `message` says why
    std::string message;             ///< one line for the user
    std::vector<std::string> files;  ///< every file written (figures, .dat, .gp)
};

/// Reads DIR/manifest.json (titles) and DIR/run-*/generations.csv, and writes DIR/figures/fitness.png and
/// fitness.svg: per stage one panel with the best and the mean population fitness per generation averaged
/// over runs, each with a min-max band across runs, plus the fitness-stage-<k>.dat and fitness.gp used.
/// Throws common::Error if the folder holds no generations.csv or one is malformed; a missing gnuplot
/// (or a gnuplot failure) is not an error: plotted = false and `message` says so.
PlotResult plotFitness(const std::string& dir);

} // namespace study
