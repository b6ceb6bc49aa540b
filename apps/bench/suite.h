// apps/bench/suite.h: the benchmark suite behind `bench`: floor, network, control step, generations.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "harness.h"

namespace bench {

/// One generation measurement: a task's workload on an evaluator with `threads` workers.
struct GenerationResult {
    std::string task;    ///< "photo_obstacles", "learning", "photo_free"
    std::string layout;  ///< the paper layout evaluated
    int threads = 1;
    int stepsPerGeneration = 0;        ///< population * trials * task steps
    int evaluationsPerGeneration = 0;  ///< genomes (each on every trial)
    int trialsPerGeneration = 0;
    Timing timing;                        ///< per generation
    double robotStepsPerSecond = 0.0;     ///< wall clock
    double robotStepsPerCpuSecond = 0.0;  ///< per second of process CPU time
    double evaluationsPerSecond = 0.0;    ///< genome evaluations per wall second
    double minorFaultsPerTrial = 0.0;     ///< page faults: > 20 would mean the World's 100 KB is returned
                                          ///< to the kernel and faulted back in on every trial
};

/// Everything `bench` reports.
struct Report {
    double loadBefore = 0.0;  ///< 1-minute load average at the start
    double loadAfter = 0.0;
    int hardwareThreads = 0;
    HarnessConfig harness;

    Timing floorStep;  ///< (1) per control step
    double floorContactFraction = 0.0;
    Timing floorBuild;   ///< the bare b2World build of one trial
    Timing networkStep;  ///< (2) Mono-9 hybrid network: forward + plastic update
    Timing controlStep;  ///< (3) runTrial per step (build amortised), LEARN, Mono-9
    double controlContactFraction = 0.0;
    Timing worldBuild;                          ///< sim::World construction (placement + bodies + first readings)
    std::vector<GenerationResult> generations;  ///< (4)

    // (5) and the projection, derived.
    double ratioControlOverFloorPlusNetwork = 0.0;      ///< CPU-time medians
    double ratioControlOverFloorPlusNetworkWall = 0.0;  ///< wall-time medians
    double speedupPhoto = 0.0;                          ///< wall time, 1 thread / 2 threads
    double speedupLearning = 0.0;
    double speedupPhotoCpu = 0.0;  ///< 2 * (CPU per generation, 1 thread) / (CPU per generation, 2 threads)
    double speedupLearningCpu = 0.0;
    double studySteps = 0.0;                     ///< robot steps of the main study
    double projectedStudySeconds2 = 0.0;         ///< from the 2-thread wall-clock rates
    double projectedStudySeconds2Cpu = 0.0;      ///< from 2-thread CPU time per step / 2 (an idle machine)
    double floorStudySeconds2 = 0.0;             ///< study steps * floor step / 2
    double floorPlusNetworkStudySeconds2 = 0.0;  ///< study steps * (floor + network) / 2
    double studyRatio = 0.0;                     ///< projected (wall) / floor
    double studyRatioCpu = 0.0;                  ///< projected (CPU) / floor
    double checksum = 0.0;                       ///< sum of results, so no measured work is optimised away
    double seconds = 0.0;                        ///< wall time of the whole run
};

/// Runs every measurement with the given repeats.
Report runSuite(const HarnessConfig& harness);

/// Runs one workload `repeats` times and nothing else, for callgrind (scripts/callgrind.sh toggles
/// collection on this function): "control" (runTrial, 8 genomes x 5 LEARN trials = 16000 steps), "floor"
/// (the same scenes and commands, bare Box2D) or "network" (16000 Mono-9 steps). Returns the steps run;
/// `checksum` gets a sum of the results. Workloads are set up inside, so collect with --toggle-collect on
/// the run* functions for per-step counts.
long profileWorkload(const std::string& which, int repeats, double& checksum);

/// A plain table.
void printTable(const Report& report, std::ostream& out);
/// All of it as one JSON object with named fields.
void printJson(const Report& report, std::ostream& out);

}  // namespace bench
