// report/replay_data.h: one recorded trial as the report page's replay data (compact, quantised JSON).
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "controller/layered_controller.h"
#include "evolution/trace.h"

namespace report {

/// What the page says about a replay besides the recording.
struct ReplayInfo {
    std::string label;       ///< the replay menu's line, e.g. "folder 1, run 3, trial 0 (fitness 2)"
    int folder = -1;         ///< index of the folder it came from (-1: a loose controller file)
    int run = -1;            ///< run index (-1: none)
    int trial = 0;           ///< index into the controller's trial seeds
    std::uint64_t seed = 0;  ///< the trial seed
    double fitness = 0.0;    ///< the trial's fitness as re-run
};

/// Quantisation of the replay arrays: activations, wheels, weights and headings as integers of 1/kValueScale,
/// positions of 1/kPoseScale cm (the page divides back; the trial itself was run at full precision).
constexpr int kValueScale = 1000;
constexpr int kPoseScale = 100;

/// The replay object the page's viewer reads (assets/report/viewer.js, `decode`): world, obstacles, lights,
/// the pose, wheels, driving layer, external inputs and collision flag per step, per layer its wiring labels,
/// weights, unit activities, plastic weights and mean plastic weight per step, and the events (collisions,
/// right and wrong touches) and light moves. `ctrl` must be the controller the recording was made with.
nlohmann::json replayJson(const evolution::TraceRecording& recording, const controller::Controller& ctrl,
                          const ReplayInfo& info);

}  // namespace report
