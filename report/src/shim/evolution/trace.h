// TEMPORARY shim until apps/replay/trace.* moves into a library after the split.
#pragma once
#include "../../../../apps/replay/trace.h"
namespace evolution { using replay::TraceRecorder; using replay::TraceRecording; using replay::TraceStep; }
