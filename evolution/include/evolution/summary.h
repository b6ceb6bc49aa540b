// evolution/summary.h: the summary statistic of a sample (mean, median, quartiles, range).
#pragma once

#include <vector>

namespace evolution {

/// Summary numbers of a sample.
struct Summary {
    double mean = 0.0;
    double median = 0.0;
    double q1 = 0.0;  ///< 25th percentile (linear interpolation between order statistics)
    double q3 = 0.0;  ///< 75th percentile
    double min = 0.0;
    double max = 0.0;
    int n = 0;
};

/// Mean, median, quartiles, min and max; NaN fields for an empty sample.
Summary summarize(std::vector<double> values);

/// summarize() of the finite values only (NaN and infinities dropped; n counts what is left), as the
/// summary files and figures report a metric some runs have no value for.
Summary summarizeFinite(const std::vector<double>& values);

/// The interquartile range q3 - q1 (NaN for an empty sample).
double iqr(const Summary& summary);

}  // namespace evolution
