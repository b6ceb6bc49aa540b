// apps/replay/main.cpp: replay a saved controller (or a reference one) on its trials; check, trace, draw.
#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"
#include "options.h"
#include "render.h"
#include "storage/atomic_file.h"
#include "subject.h"
#include "trace.h"

namespace {

/// The picture's title line: what ran, on which task, and how the traced trial scored.
std::string renderTitle(const replay::Subject& subject, int trial, const evolution::TrialResult& result)
{
    const evolution::TaskConfig& task = subject.context.task;
    char text[256];
    std::snprintf(text, sizeof text, "%s, %d obstacles, trial %d: fitness %.4g (%s)", evolution::toString(task.kind),
                  task.obstacles, trial, result.fitness, subject.source.c_str());
    return text;
}

int run(int argc, const char* const* argv)
{
    const replay::Options options = replay::parseOptions(argc, argv);
    if (options.help) {
        std::fputs(options.usage.c_str(), stdout);
        return 0;
    }
    if (options.version) {
        std::fputs(cli::versionText("replay").c_str(), stdout);
        return 0;
    }
    const replay::Subject subject = replay::makeSubject(options);

    // The recorder watches one trial; it reads the plastic masks from a controller decoded like the trial's.
    const bool record = !options.tracePath.empty() || !options.renderPath.empty();
    std::unique_ptr<controller::Controller> decoded;
    std::unique_ptr<replay::TraceRecorder> recorder;
    if (record) {
        decoded = std::make_unique<controller::Controller>(controller::Controller::build(
            subject.controller.layout, subject.controller.genome, subject.plasticity, subject.lesioned));
        recorder = std::make_unique<replay::TraceRecorder>(*decoded);
    }
    const replay::Outcome outcome = replay::runSubject(subject, options.traceTrial, recorder.get());
    nlohmann::json written = nlohmann::json::object();  // every file written, by the flag that asked for it

    if (!options.tracePath.empty()) {
        try {
            storage::writeFileAtomic(options.tracePath, replay::traceCsv(recorder->recording()),
                                     storage::PathOrigin::UserNamed);
            written["trace"] = options.tracePath;
        } catch (const std::exception& e) {
            common::rethrowWithContext("--trace", e);
        }
    }
    if (!options.renderPath.empty()) {
        replay::RenderSettings settings;
        settings.size = options.size;
        settings.title =
            renderTitle(subject, options.traceTrial, outcome.trials[static_cast<std::size_t>(options.traceTrial)]);
        try {
            replay::renderTrial(recorder->recording(), settings, options.renderFormat, options.renderPath);
            written["render"] = options.renderPath;
        } catch (const std::exception& e) {
            common::rethrowWithContext("--render", e);
        }
    }

    if (options.json) {
        nlohmann::json summary = replay::summaryJson(subject, outcome);
        summary["written"] = written;
        std::printf("%s\n", summary.dump(2).c_str());
    } else {
        std::fputs(replay::summaryText(subject, outcome).c_str(), stdout);
        const std::string trial = " (trial " + std::to_string(options.traceTrial) + ")";
        if (written.contains("trace")) std::printf("trace: %s%s\n", options.tracePath.c_str(), trial.c_str());
        if (written.contains("render")) std::printf("render: %s%s\n", options.renderPath.c_str(), trial.c_str());
    }
    return outcome.reproduced.value_or(true) ? 0 : 1;
}

int mainBody(int argc, char** argv)
{
    try {
        return run(argc, argv);
    } catch (const common::Error& e) {
        std::fprintf(stderr, "replay: %s\n", e.what());
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("replay");
    } catch (const std::exception& e) {
        // Anything else escaping is still reported on one line, never as an abort.
        std::fprintf(stderr, "replay: %s\n", e.what());
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("replay", mainBody(argc, argv)); }
