// cli/stop_signals.h: the apps' one way to take SIGINT and SIGTERM.
#pragma once

namespace cli {

// Installs `handler` for SIGINT and SIGTERM, except for a signal the caller ignores (`nohup`, a background job of a
// script), which stays ignored.
void handleStopSignals(void (*handler)(int));

}  // namespace cli
