// study/src/learning_traces.cpp: the learning-layer analysis of paper 3.2.4 over replay --trace CSVs.
#include "study/learning_traces.h"

#include <algorithm>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.h"
#include "storage/csv.h"

namespace study {

namespace {

constexpr int kSwitchWindow = 10;  // steps after the first wrong touch in which a switch must show

void addTo(OutputPhase& phase, double value)
{
    if (phase.steps == 0) {
        phase.min = phase.max = value;
    } else {
        phase.min = std::min(phase.min, value);
        phase.max = std::max(phase.max, value);
    }
    phase.mean += value;  // a sum until finish()
    ++phase.steps;
}

void finish(OutputPhase& phase)
{
    if (phase.steps > 0) {
        phase.mean /= phase.steps;
    } else {
        phase.mean = phase.min = phase.max = std::numeric_limits<double>::quiet_NaN();
    }
}

}  // namespace

LearningTraceAnalysis analyzeLearningTraces(const std::vector<std::string>& csvTexts,
                                            const std::vector<std::string>& sources, const std::string& outputColumn)
{
    LearningTraceAnalysis analysis;
    for (std::size_t f = 0; f < csvTexts.size(); ++f) {
        const std::string source = f < sources.size() ? sources[f] : "trace " + std::to_string(f);
        std::istringstream in(csvTexts[f]);
        std::string line;
        if (!std::getline(in, line)) throw common::Error(source + ": empty trace");
        const std::vector<std::string> header = storage::splitCsvLine(line, source + ":1");
        std::map<std::string, std::size_t> column;
        for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
        for (const std::string& name : {outputColumn, std::string("right_touches"), std::string("wrong_touches")})
            if (!column.count(name)) throw common::Error(source + ": trace has no column '" + name + "'");
        // A row holds the output computed this step, from inputs that show the previous step's touch; a touch
        // counted in row i therefore first reaches the learning layer in row i + 1.
        enum class Phase {
            Default,
            AfterWrong,
            AfterRight
        } phase = Phase::Default;
        int right = 0;
        int wrong = 0;
        double atWrong = 0.0;  // the output in the row of the first wrong touch (not yet sensed)
        bool firstWrongSeen = false;
        int switchCheckIn = 0;  // rows left in the window after the first wrong touch
        double windowMax = -std::numeric_limits<double>::infinity();
        int lineNumber = 1;
        while (std::getline(in, line)) {
            ++lineNumber;
            if (line.empty()) continue;
            const std::vector<std::string> cells =
                storage::splitCsvLine(line, source + ":" + std::to_string(lineNumber));
            if (cells.size() != header.size())
                throw common::Error(source + ":" + std::to_string(lineNumber) + ": expected " +
                                    std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
            double output = 0.0;
            int rowRight = 0;
            int rowWrong = 0;
            try {
                output = std::stod(cells[column[outputColumn]]);
                rowRight = std::stoi(cells[column["right_touches"]]);
                rowWrong = std::stoi(cells[column["wrong_touches"]]);
            } catch (const std::exception&) {
                throw common::Error(source + ":" + std::to_string(lineNumber) + ": expected numbers");
            }
            if (switchCheckIn > 0) {
                windowMax = std::max(windowMax, output);
                if (--switchCheckIn == 0) analysis.switched += (atWrong < 0.5 && windowMax > 0.5) ? 1 : 0;
            }
            switch (phase) {
            case Phase::Default: addTo(analysis.beforeFirstTouch, output); break;
            case Phase::AfterWrong: addTo(analysis.afterWrongTouch, output); break;
            case Phase::AfterRight: addTo(analysis.afterRightTouch, output); break;
            }
            if (rowWrong > wrong) {
                phase = Phase::AfterWrong;
                if (!firstWrongSeen) {
                    firstWrongSeen = true;
                    atWrong = output;
                    switchCheckIn = kSwitchWindow;
                    ++analysis.trialsWithWrongTouch;
                }
            } else if (rowRight > right) {
                phase = Phase::AfterRight;
            }
            right = rowRight;
            wrong = rowWrong;
        }
        if (switchCheckIn > 0) analysis.switched += (atWrong < 0.5 && windowMax > 0.5) ? 1 : 0;  // trace ended first
        analysis.rightTouches += right;
        analysis.wrongTouches += wrong;
        ++analysis.trials;
    }
    finish(analysis.beforeFirstTouch);
    finish(analysis.afterWrongTouch);
    finish(analysis.afterRightTouch);
    return analysis;
}

}  // namespace study
