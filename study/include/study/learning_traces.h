// study/learning_traces.h: the learning-layer analysis of paper 3.2.4 over replay --trace files.
#pragma once

#include <string>
#include <vector>

namespace study {

/// What a learning layer output in one phase of its lives.
struct OutputPhase {
    int steps = 0;
    double mean = 0.0;
    double min = 0.0;
    double max = 0.0;
};

/// The learning-layer analysis of paper 3.2.4 over replay --trace files of an L1+L2+L3 controller.
struct LearningTraceAnalysis {
    int trials = 0;
    int trialsWithWrongTouch = 0;
    int switched = 0;  ///< trials whose output was < 0.5 at the first wrong touch and > 0.5 within 10 steps
    int rightTouches = 0;
    int wrongTouches = 0;
    OutputPhase beforeFirstTouch;  ///< the default output (steps up to and including the first touch)
    OutputPhase afterWrongTouch;   ///< steps after a wrong touch, up to the next touch
    OutputPhase afterRightTouch;   ///< steps after a right touch, up to the next touch
};

/// Analyses trace CSVs (replay's columns; `outputColumn` is the learning layer's output, e.g. "learning_out0").
/// Throws common::Error naming the trace and the missing column.
LearningTraceAnalysis analyzeLearningTraces(const std::vector<std::string>& csvTexts,
                                            const std::vector<std::string>& sources, const std::string& outputColumn);

}  // namespace study
