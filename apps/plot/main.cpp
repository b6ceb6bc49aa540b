// apps/plot/main.cpp: `plot DIR` draws DIR/figures/fitness.{png,svg} from DIR/run-*/generations.csv.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

#include "cli/command_line.h"
#include "cli/stop_signals.h"
#include "cli/version.h"
#include "common/error.h"
#include "study/fitness_plot.h"

namespace {

// The signal that asked plot to stop, 0 if none (the app's one piece of static mutable state: a signal handler
// can reach nothing else). plotFitness polls it while gnuplot runs.
std::atomic<int> g_stopSignal{0};

extern "C" void onStopSignal(int signal)
{
    int none = 0;
    if (!g_stopSignal.compare_exchange_strong(none, signal)) {
        ::signal(signal, SIG_DFL);  // a second signal: stop at once (gnuplot dies with plot)
        ::raise(signal);
    }
}

// SIGINT and SIGTERM end gnuplot and remove its temporaries before plot exits; an ignored signal stays ignored.
void handleStopSignals() { cli::handleStopSignals(onStopSignal); }

int mainBody(int argc, char** argv)
{
    if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
        std::printf(
            "usage: plot DIR | plot --version\n  draws DIR/figures/fitness.png and .svg (best and mean fitness per\n"
            "  generation, averaged over runs, with a min-max band across runs; one panel per stage) with gnuplot\n");
        return 0;
    }
    if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
        std::printf("%s", cli::versionText("plot").c_str());
        return 0;
    }
    if (argc != 2) {
        std::fprintf(stderr, "plot: expected one argument, the output folder of an evolve job (plot DIR)\n");
        return 2;
    }
    try {
        handleStopSignals();
        study::PlotOptions options;
        options.stopRequest = &g_stopSignal;
        const study::PlotResult result = study::plotFitness(argv[1], options);
        if (result.interrupted) {
            std::fprintf(stderr, "plot: %s\n", result.message.c_str());
            return 128 + result.signal;
        }
        if (result.failed) {
            std::fprintf(stderr, "plot: %s\n", result.message.c_str());
            return 2;
        }
        std::printf("%s\n", result.message.c_str());
        return 0;
    } catch (const common::Error& e) {
        std::fprintf(stderr, "plot: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("plot");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "plot: %s\n", e.what());
        return 2;
    }
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("plot", mainBody(argc, argv)); }
