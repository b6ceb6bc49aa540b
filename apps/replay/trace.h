// apps/replay/trace.h: replay --trace's CSV of a recorded trial (the recording itself: evolution/trace.h).
#pragma once

#include <string>
#include <vector>

#include "evolution/trace.h"

namespace replay {

using evolution::TraceRecorder;
using evolution::TraceRecording;
using evolution::TraceStep;

/// The CSV header: time, x, y, heading, left, right, driving_layer, the external inputs by name, every layer's
/// outputs (<layer>_out<k>), every layer's mean plastic weight (<layer>_mean_plastic_w), the counters and the
/// light positions. Times in s, lengths in cm, angles in rad.
std::vector<std::string> traceColumns(const TraceRecording& recording);
/// Header plus one row per step; numbers in their shortest exact form, a blank cell for a layer without plastic synapses.
std::string traceCsv(const TraceRecording& recording);

}  // namespace replay
