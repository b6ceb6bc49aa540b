// apps/bench/main.cpp: `bench`: the floor, the network step, the control step and whole generations, in one run.
#include <benchmark/benchmark.h>

#include <cstring>
#include <exception>
#include <iomanip>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/version.h"
#include "sim/allocator.h"
#include "suite.h"

namespace {

void usage(std::ostream& out)
{
    out << "usage: bench [--json] [--repeats N] [--min-time SECONDS] [--no-tune]\n"
           "       bench --profile control|floor|network [--repeats N]   one workload only, for callgrind\n"
           "       bench --profile hash   a hash of every step of 150 trials (bit-identity check)\n"
           "       bench --profile solver-substeps|solver-iterations   one trial at the solver-work limit "
           "(sim::kMaxSolverWork)\n"
           "       bench --cases [Google Benchmark flags]   the individual sim/controller cases\n"
           "       bench --version   the version and the git commit this build was made from\n";
}

int mainBody(int argc, char** argv)
{
    // Without it a trial's World build can cost ~330 us instead of ~12 us (sim/allocator.h); `--no-tune`
    // keeps glibc's defaults to show the difference.
    bool tune = true;
    for (int i = 1; i < argc; ++i) tune = tune && std::strcmp(argv[i], "--no-tune") != 0;
    if (tune) sim::configureAllocator();
    if (argc > 1 && std::strcmp(argv[1], "--cases") == 0) {
        // The Google Benchmark cases of sim_bench.cpp and controller_bench.cpp, with Google's own flags.
        std::vector<char*> args{argv[0]};
        for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
        int count = static_cast<int>(args.size());
        benchmark::Initialize(&count, args.data());
        if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return 0;
    }
    bool json = false;
    std::string profile;
    bench::HarnessConfig harness;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "--json") {
                json = true;
            } else if (arg == "--repeats" && i + 1 < argc) {
                harness.repeats = std::stoi(argv[++i]);
            } else if (arg == "--min-time" && i + 1 < argc) {
                harness.minSecondsPerRepeat = std::stod(argv[++i]);
            } else if (arg == "--profile" && i + 1 < argc) {
                profile = argv[++i];
            } else if (arg == "--no-tune") {
                // handled above
            } else if (arg == "--help" || arg == "-h") {
                usage(std::cout);
                return 0;
            } else if (arg == "--version") {
                std::cout << cli::versionText("bench");
                return 0;
            } else {
                std::cerr << "bench: unknown argument '" << arg << "'\n";
                usage(std::cerr);
                return 2;
            }
        }
        // Bounded so a typo cannot keep the machine busy for days (a suite at the defaults takes seconds a repeat).
        if (harness.repeats < 1 || harness.repeats > 1000)
            throw std::invalid_argument("--repeats " + std::to_string(harness.repeats) + ": expected 1..1000");
        if (!(harness.minSecondsPerRepeat > 0.0 && harness.minSecondsPerRepeat <= 3600.0))
            throw std::invalid_argument("--min-time " + std::to_string(harness.minSecondsPerRepeat) +
                                        ": expected a number of seconds in (0, 3600]");
        if (!profile.empty()) {
            double checksum = 0.0;
            const long steps = bench::profileWorkload(profile, harness.repeats, checksum);
            std::cout << std::setprecision(17) << "steps " << steps << " checksum " << checksum << "\n";
            return 0;
        }
        const bench::Report report = bench::runSuite(harness);
        if (json) {
            bench::printJson(report, std::cout);
        } else {
            bench::printTable(report, std::cout);
        }
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("bench");
    } catch (const std::exception& e) {
        std::cerr << "bench: " << e.what() << "\n";
        return 2;  // bad input, as in every app
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("bench", mainBody(argc, argv)); }
