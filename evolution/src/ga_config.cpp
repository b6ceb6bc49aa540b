// evolution/src/ga_config.cpp: GA parameter validation.
#include "evolution/ga_config.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace evolution {

namespace {

[[noreturn]] void rangeError(const char* field, double value, const char* expected)
{
    std::ostringstream message;
    message << "ga." << field << " = " << value << ": expected " << expected;
    throw common::Error(message.str());
}

}  // namespace

void GaConfig::validate() const
{
    if (population < 2 || population > 100000 || population % 2 != 0)
        rangeError("population", population, "an even number in 2..100000");
    if (elites < 0 || elites > population) rangeError("elites", elites, "0..population");
    if (trials < 1 || trials > 100000) rangeError("trials", trials, "1..100000");
    if (!(mutationRate >= 0.0 && mutationRate <= 1.0)) rangeError("mutationRate", mutationRate, "[0, 1]");
    if (!(weightSigma >= 0.0 && weightSigma <= 10.0)) rangeError("weightSigma", weightSigma, "[0, 10]");
    if (!(connectionAddFactor >= 0.0 && connectionAddFactor * mutationRate <= 1.0))
        rangeError("connectionAddFactor", connectionAddFactor, ">= 0 with connectionAddFactor * mutationRate <= 1");
}

Aggregation parseAggregation(const std::string& text)
{
    if (text == "min") return Aggregation::Min;
    if (text == "mean") return Aggregation::Mean;
    throw common::Error("expected \"min\" or \"mean\", got \"" + text + "\"");
}

const char* toString(Aggregation aggregation) { return aggregation == Aggregation::Min ? "min" : "mean"; }

}  // namespace evolution
