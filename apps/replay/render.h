// apps/replay/render.h: drawing a recorded trial (Cairo) as a PNG, an SVG, or an animated GIF (giflib).
#pragma once

#include <string>

#include "options.h"
#include "trace.h"

namespace replay {

/// What a picture shows besides the recording.
struct RenderSettings {
    int size = 600;          ///< image width and height, px
    std::string title;       ///< one line at the top: task, fitness, controller
    int gifFrameStride = 2;  ///< a GIF frame every this many control steps
};

/// Draws the arena, obstacles, lights (A red, B green, the target ringed), the trajectory coloured by the
/// driving layer, touches and light moves, a legend and the title. A GIF animates the trial (robot disc, heading
/// and trail). The image is encoded in memory and written with storage::writeFileAtomic, so a failure
/// (common::Error naming the path) leaves no partial file.
void renderTrial(const TraceRecording& recording, const RenderSettings& settings, RenderFormat format,
                 const std::string& path);

}  // namespace replay
