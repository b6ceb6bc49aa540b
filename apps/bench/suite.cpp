// apps/bench/suite.cpp: the measurements of `bench` and their table / JSON output.
#include "suite.h"

#include <sys/resource.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/rng.h"
#include "controller/layered_controller.h"
#include "controller/network.h"
#include "controller/paper_layouts.h"
#include "evolution/evaluator.h"
#include "evolution/operators.h"
#include "evolution/task.h"
#include "floor.h"
#include "sim/world.h"
#include "storage/world_profile.h"

namespace bench {

namespace {

// The main study (SPEC section 2, 10 runs each, population 30, 5 trials): robot steps per task family.
// LEARN 400 steps: E1, E1b, E4, E5.3, E6a, E6b = 6 * 30*5*400*100*10 = 360e6.
// PHOTO-obs 200 steps: E1c, E2 (gen 100-199), E3, E5.2 = 4 * 30e6 = 120e6.
// PHOTO-free 200 steps: E1d, E2 (gen 0-99), E5.1 = 3 * 30e6 = 90e6. Total 570e6.
constexpr double kStudyLearnSteps = 360e6;
constexpr double kStudyPhotoObstacleSteps = 120e6;
constexpr double kStudyPhotoFreeSteps = 90e6;

constexpr int kPopulation = 30;
constexpr int kTrials = 5;

controller::ControllerGenome randomGenome(const controller::ControllerLayout& layout, common::Rng& rng)
{
    controller::ControllerGenome genome;
    for (const controller::LayerSpec& spec : layout.layers)
        genome.layers.push_back(evolution::randomLayer(spec.shape, rng));
    return genome;
}

long minorFaults()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
}

/// Records each trial's scene and wheel commands, for the floor to replay.
class Recorder : public evolution::StepObserver {
public:
    explicit Recorder(std::vector<FloorTrial>& trials) : m_trials(trials) {}
    void onStart(const sim::World& world) override
    {
        FloorTrial trial;
        for (const sim::Obstacle& o : world.obstacles()) {
            trial.obstacles.push_back({o.centre.x, o.centre.y, o.halfWidth, o.halfHeight, o.angle});
        }
        const sim::Vec2 a = world.light(sim::LightId::A);
        const sim::Vec2 b = world.light(sim::LightId::B);
        trial.lights = {a.x, a.y, b.x, b.y};
        trial.x = world.pose().x;
        trial.y = world.pose().y;
        trial.heading = world.pose().heading;
        m_trials.push_back(trial);
    }
    void onStep(const evolution::StepView& view) override
    {
        m_trials.back().commands.push_back({view.output.left, view.output.right});
        m_contacts += view.events.collided ? 1 : 0;
        ++m_steps;
    }
    double contactFraction() const
    {
        return m_steps > 0 ? static_cast<double>(m_contacts) / static_cast<double>(m_steps) : 0.0;
    }

private:
    std::vector<FloorTrial>& m_trials;
    long m_contacts = 0;
    long m_steps = 0;
};

struct Workload {
    std::string task;
    std::string layoutName;
    evolution::TaskKind kind;
    int obstacles;
};

/// The world every measurement but `--profile hash` runs in: the presets' default profile.
const sim::WorldConfig& benchWorld()
{
    static const sim::WorldConfig world = storage::worldProfile(storage::kDefaultWorldProfile);
    return world;
}

/// The floor does the Box2D work of that world: its arena, speed, substeps, IR range, and light rays only when
/// the world occludes lights (without occlusion sim casts none).
FloorSettings floorSettingsOf(const sim::WorldConfig& w)
{
    FloorSettings s;
    s.arena = w.arenaWidth;  // the floor's arena is square; the profiles' are
    s.robotRadius = w.robotRadius;
    s.wheelBase = w.wheelBase;
    s.maxWheelSpeed = w.maxWheelSpeed;
    s.controlPeriod = w.controlPeriod;
    s.physicsSubsteps = w.physicsSubsteps;
    s.velocityIterations = w.velocityIterations;
    s.positionIterations = w.positionIterations;
    s.continuousPhysics = w.continuousPhysics;
    s.irRange = w.irRange;
    s.irAngle = w.irAngle;
    s.lightRays = w.lightOcclusion;
    return s;
}

/// One task's generation on 1 and on 2 threads, interleaved repeat by repeat (the same load for both), each
/// chunk a generation with new trial seeds (the same sequence of seeds for both thread counts).
std::array<GenerationResult, 2> measureGenerations(const Workload& w, const HarnessConfig& harness)
{
    const controller::ControllerLayout layout = controller::paperLayout(w.layoutName);
    common::Rng rng(2024);
    std::vector<controller::ControllerGenome> genomes;
    for (int i = 0; i < kPopulation; ++i) genomes.push_back(randomGenome(layout, rng));
    struct PerThreads {
        evolution::EvaluationBatch batch;
        std::unique_ptr<evolution::Evaluator> evaluator;
        std::vector<evolution::Evaluation> out;
        std::uint64_t generation = 0;
        long trials = 0;
        long faults = 0;
    };
    std::array<PerThreads, 2> runs;
    std::vector<std::function<long()>> chunks;
    for (std::size_t k = 0; k < 2; ++k) {
        PerThreads& p = runs[k];
        p.batch.layout = &layout;
        p.batch.genomes = &genomes;
        p.batch.context.task = evolution::defaultTask(w.kind, w.obstacles);
        p.batch.context.world = benchWorld();
        p.batch.trialSeeds.resize(kTrials);
        p.evaluator = evolution::makeThreadPoolEvaluator(static_cast<int>(k) + 1);
        chunks.push_back([&p] {
            for (int t = 0; t < kTrials; ++t) {
                p.batch.trialSeeds[static_cast<std::size_t>(t)] =
                    common::deriveSeed({p.generation, static_cast<std::uint64_t>(t)});
            }
            ++p.generation;
            const long before = minorFaults();
            p.evaluator->evaluate(p.batch, p.out);
            p.faults += minorFaults() - before;
            p.trials += kPopulation * kTrials;
            return 1L;
        });
    }
    const std::vector<Timing> timings = measureInterleaved(chunks, harness);

    std::array<GenerationResult, 2> results;
    for (std::size_t k = 0; k < 2; ++k) {
        GenerationResult& r = results[k];
        const Timing& timing = timings[k];
        r.task = w.task;
        r.layout = w.layoutName;
        r.threads = static_cast<int>(k) + 1;
        r.evaluationsPerGeneration = kPopulation;
        r.trialsPerGeneration = kPopulation * kTrials;
        r.stepsPerGeneration = kPopulation * kTrials * runs[k].batch.context.task.steps;
        r.timing = timing;
        r.robotStepsPerSecond = 1e9 * r.stepsPerGeneration / timing.wallNs;
        r.robotStepsPerCpuSecond = 1e9 * r.stepsPerGeneration / timing.cpuNs;
        r.evaluationsPerSecond = 1e9 * r.evaluationsPerGeneration / timing.wallNs;
        r.minorFaultsPerTrial = static_cast<double>(runs[k].faults) / static_cast<double>(runs[k].trials);
    }
    return results;
}

const GenerationResult* find(const Report& report, const std::string& task, int threads)
{
    for (const GenerationResult& g : report.generations) {
        if (g.task == task && g.threads == threads) return &g;
    }
    return nullptr;
}

/// (3)'s workload: LEARN with ten obstacles, Mono-9 hybrid genomes (random, as in generation 0), trials run by
/// runTrial as the evaluators call it (world build included).
struct ControlWorkload {
    controller::ControllerLayout layout = controller::monoLayout();
    std::vector<controller::Controller> controllers;
    evolution::TrialContext context;
    std::vector<std::uint64_t> seeds;
    long steps() const { return static_cast<long>(controllers.size() * seeds.size()) * context.task.steps; }
};

ControlWorkload makeControlWorkload()
{
    ControlWorkload w;
    common::Rng rng(7);
    for (int i = 0; i < 8; ++i)
        w.controllers.push_back(controller::Controller::build(w.layout, randomGenome(w.layout, rng)));
    w.context.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    w.context.world = benchWorld();
    for (std::uint64_t s = 0; s < 5; ++s) w.seeds.push_back(common::deriveSeed({123, s}));
    return w;
}

// Not inlined: scripts/callgrind.sh collects inside this function only.
[[gnu::noinline]] double runControl(const ControlWorkload& w)
{
    double sum = 0.0;
    for (const controller::Controller& ctrl : w.controllers) {
        for (std::uint64_t seed : w.seeds) sum += evolution::runTrial(ctrl, w.context, seed).fitness;
    }
    return sum;
}

/// Runs the workload once with a recorder; returns the trials' contact fraction.
double recordFloorTrials(const ControlWorkload& w, std::vector<FloorTrial>& trials)
{
    Recorder recorder(trials);
    for (const controller::Controller& ctrl : w.controllers) {
        for (std::uint64_t seed : w.seeds) evolution::runTrial(ctrl, w.context, seed, &recorder);
    }
    return recorder.contactFraction();
}

/// The 9-6-2 hybrid network (Mono-9: 8 external inputs + the bias, 6 hidden, 2 outputs, 66 synapses, each
/// fixed or plastic by its type gene) exactly as the control step runs it: decoded by Controller::build from
/// the Mono-9 layout (so the feedback input is flagged signed), on a pool of sensor-like inputs.
struct NetworkWorkload {
    controller::Network net;
    controller::NetworkState state;
    std::vector<std::array<double, 8>> pool;
};

NetworkWorkload makeNetworkWorkload()
{
    common::Rng rng(12345);
    const controller::ControllerLayout layout = controller::monoLayout();
    const controller::Controller mono = controller::Controller::build(layout, randomGenome(layout, rng));
    NetworkWorkload w{mono.networks().front(), {}, std::vector<std::array<double, 8>>(64)};
    if (w.net.shape().inputs != 8 || w.net.shape().hidden != 6 || w.net.shape().outputs != 2 || !w.net.shape().bias ||
        w.net.shape().kind != controller::SynapseKind::Hybrid) {
        throw std::logic_error("bench: the Mono-9 layout is no longer the 9-6-2 hybrid network");
    }
    w.state = controller::makeState(w.net);
    controller::resetLife(w.net, w.state, rng);
    for (auto& v : w.pool) {
        for (double& x : v) x = rng.uniform();
        v[7] = rng.bernoulli(0.1) ? (rng.bernoulli(0.5) ? 1.0 : -1.0) : 0.0;  // feedback: mostly 0, sometimes +-1
    }
    return w;
}

[[gnu::noinline]] double runNetwork(NetworkWorkload& w, int steps)
{
    for (int i = 0; i < steps; ++i) controller::step(w.net, w.state, w.pool[static_cast<std::size_t>(i & 63)]);
    return w.state.output[0];
}

/// Hashes the bits of every step's inputs, outputs, pose and events: a change anywhere in sensing, control or
/// physics changes it. Used to show that hot-path changes leave trials bit-identical.
class TraceHash : public evolution::StepObserver {
public:
    void onStep(const evolution::StepView& view) override
    {
        for (int i = 0; i < controller::kExternalInputCount; ++i) mix(view.external[i]);
        mix(view.output.left);
        mix(view.output.right);
        const sim::Pose p = view.world->pose();
        mix(p.x);
        mix(p.y);
        mix(p.heading);
        mix(view.events.collided ? 1.0 : 0.0);
        mix(view.events.touched ? 1.0 : 0.0);
        mix(view.events.newCollision ? 1.0 : 0.0);
        mix(view.events.correct ? 1.0 : 0.0);
        mix(static_cast<double>(view.events.touchedLight));
        mix(static_cast<double>(view.world->collisions()));
        mix(static_cast<double>(view.world->rightTouches() - 7 * view.world->wrongTouches()));
    }
    std::uint64_t value() const { return m_hash; }

private:
    void mix(double v)
    {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        m_hash = (m_hash ^ bits) * 0x100000001b3ULL;  // FNV-1a over 64-bit words
    }
    std::uint64_t m_hash = 0xcbf29ce484222325ULL;
};

}  // namespace

Report runSuite(const HarnessConfig& harness)
{
    Report report;
    const auto start = std::chrono::steady_clock::now();
    report.loadBefore = loadAverage1();
    report.hardwareThreads = static_cast<int>(std::thread::hardware_concurrency());
    report.harness = harness;

    ControlWorkload control = makeControlWorkload();
    const long stepsPerChunk = control.steps();
    std::vector<FloorTrial> floorTrials;
    report.controlContactFraction = recordFloorTrials(control, floorTrials);

    // (3) the control step, (1) the floor (the same scenes and wheel commands, bare Box2D) and (2) the network
    // step, interleaved repeat by repeat so that all three see the same load; (5) is taken repeat by repeat.
    double sink = 0.0;
    const FloorSettings floorSettings = floorSettingsOf(benchWorld());
    FloorStats floorStats;
    NetworkWorkload network = makeNetworkWorkload();
    const std::vector<Timing> steps = measureInterleaved({[&] {
                                                              sink += runControl(control);
                                                              return stepsPerChunk;
                                                          },
                                                          [&] {
                                                              floorStats = runFloor(floorTrials, floorSettings);
                                                              sink += floorStats.checksum;
                                                              return floorStats.steps;
                                                          },
                                                          [&] {
                                                              sink += runNetwork(network, 10000);
                                                              return 10000L;
                                                          }},
                                                         harness);
    report.controlStep = steps[0];
    report.floorStep = steps[1];
    report.networkStep = steps[2];
    report.floorContactFraction = static_cast<double>(floorStats.contactSteps) / static_cast<double>(floorStats.steps);
    std::vector<FloorTrial> emptyTrials = floorTrials;
    for (FloorTrial& t : emptyTrials) t.commands.clear();
    report.floorBuild = measure(
        [&] {
            runFloor(emptyTrials, floorSettings);
            return static_cast<long>(emptyTrials.size());
        },
        harness);

    // sim::World's build alone (placement by rejection sampling, bodies, first readings).
    sim::WorldConfig worldConfig = benchWorld();
    worldConfig.obstacleCount = 10;  // LEARN's, as runTrial sets it from the task
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    std::uint64_t buildSeed = 0;
    report.worldBuild = measure(
        [&] {
            for (int i = 0; i < 100; ++i) {
                const sim::World world(worldConfig, buildSeed++, setup);
                sink += world.pose().x;
            }
            return 100L;
        },
        harness);

    // (4) Generations: population 30 on 5 shared trials, random genomes, 1 and 2 threads.
    const Workload workloads[3] = {
        {"photo_obstacles", controller::kL1L2Layout, evolution::TaskKind::Phototaxis, 10},  // E3
        {"learning", controller::kMonoLayout, evolution::TaskKind::Learning, 10},           // E1
        {"photo_free", controller::kL1Layout, evolution::TaskKind::Phototaxis, 0},          // E5.1, for the projection
    };
    for (const Workload& w : workloads) {
        for (const GenerationResult& g : measureGenerations(w, harness)) report.generations.push_back(g);
    }
    report.checksum = sink;

    // (5) Ratios and the projection.
    report.ratioControlOverFloorPlusNetwork =
        medianRatio(report.controlStep, {&report.floorStep, &report.networkStep}, true);
    report.ratioControlOverFloorPlusNetworkWall =
        medianRatio(report.controlStep, {&report.floorStep, &report.networkStep}, false);
    const GenerationResult* p1 = find(report, "photo_obstacles", 1);
    const GenerationResult* p2 = find(report, "photo_obstacles", 2);
    const GenerationResult* l1 = find(report, "learning", 1);
    const GenerationResult* l2 = find(report, "learning", 2);
    const GenerationResult* f2 = find(report, "photo_free", 2);
    report.speedupPhoto = medianRatio(p1->timing, {&p2->timing}, false);
    report.speedupLearning = medianRatio(l1->timing, {&l2->timing}, false);
    report.speedupPhotoCpu = 2.0 * p1->timing.cpuNs / p2->timing.cpuNs;
    report.speedupLearningCpu = 2.0 * l1->timing.cpuNs / l2->timing.cpuNs;
    report.studySteps = kStudyLearnSteps + kStudyPhotoObstacleSteps + kStudyPhotoFreeSteps;
    report.projectedStudySeconds2 = kStudyLearnSteps / l2->robotStepsPerSecond +
        kStudyPhotoObstacleSteps / p2->robotStepsPerSecond + kStudyPhotoFreeSteps / f2->robotStepsPerSecond;
    report.projectedStudySeconds2Cpu = 0.5 *
        (kStudyLearnSteps / l2->robotStepsPerCpuSecond + kStudyPhotoObstacleSteps / p2->robotStepsPerCpuSecond +
         kStudyPhotoFreeSteps / f2->robotStepsPerCpuSecond);
    report.floorStudySeconds2 = 0.5 * report.studySteps * report.floorStep.cpuNs * 1e-9;
    report.floorPlusNetworkStudySeconds2 =
        0.5 * report.studySteps * (report.floorStep.cpuNs + report.networkStep.cpuNs) * 1e-9;
    report.studyRatio = report.projectedStudySeconds2 / report.floorStudySeconds2;
    report.studyRatioCpu = report.projectedStudySeconds2Cpu / report.floorStudySeconds2;
    report.loadAfter = loadAverage1();
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

void printTable(const Report& r, std::ostream& out)
{
    out << std::fixed;
    out << "bench: world '" << storage::kDefaultWorldProfile << "', " << r.hardwareThreads
        << " hardware threads, load average " << std::setprecision(2) << r.loadBefore << " -> " << r.loadAfter
        << ", medians of " << r.harness.repeats << " repeats (>= " << r.harness.minSecondsPerRepeat << " s each)\n";
    out << "CPU = process CPU time (the repeatable figure on a shared machine); wall = elapsed time; load = 1-min "
           "load\n"
           "average after each measurement (above 2 on this 2-core machine, wall figures include waiting)\n\n";
    const auto row = [&](const char* name, const Timing& t, const char* unit) {
        out << "  " << std::left << std::setw(44) << name << std::right << std::setprecision(1) << std::setw(10)
            << t.cpuNs << std::setw(12) << t.wallNs << std::setprecision(2) << std::setw(7) << t.load << "  " << unit
            << "\n";
    };
    out << "  " << std::left << std::setw(44) << "per unit" << std::right << std::setw(10) << "CPU ns" << std::setw(12)
        << "wall ns" << std::setw(7) << "load"
        << "\n";
    row("(1) floor: bare Box2D step + rays", r.floorStep, "per control step");
    row("    floor: bare b2World build", r.floorBuild, "per trial");
    row("(2) 9-6-2 hybrid network step (Mono-9)", r.networkStep, "forward pass + plastic update");
    row("(3) control step in runTrial (LEARN, Mono-9)", r.controlStep, "per control step");
    row("    sim::World build", r.worldBuild, "per trial");
    out << std::setprecision(3) << "  contact fraction: floor " << r.floorContactFraction << ", trials "
        << r.controlContactFraction << "\n\n";

    out << "  " << std::left << std::setw(17) << "generation" << std::setw(10) << "layout" << std::right << std::setw(8)
        << "threads" << std::setw(14) << "steps/s" << std::setw(14) << "steps/CPU-s" << std::setw(10) << "evals/s"
        << std::setw(14) << "faults/trial" << std::setw(7) << "load"
        << "\n";
    for (const GenerationResult& g : r.generations) {
        out << "  " << std::left << std::setw(17) << g.task << std::setw(10) << g.layout << std::right << std::setw(8)
            << g.threads << std::setprecision(0) << std::setw(14) << g.robotStepsPerSecond << std::setw(14)
            << g.robotStepsPerCpuSecond << std::setprecision(1) << std::setw(10) << g.evaluationsPerSecond
            << std::setprecision(2) << std::setw(14) << g.minorFaultsPerTrial << std::setw(7) << g.timing.load << "\n";
    }
    out << "\n" << std::setprecision(3);
    out << "  (3) / ((1) + (2))                      " << r.ratioControlOverFloorPlusNetwork << " CPU, "
        << r.ratioControlOverFloorPlusNetworkWall << " wall   target <= 1.15\n";
    out << "  2-thread speed-up, photo_obstacles      " << r.speedupPhoto << " wall, " << r.speedupPhotoCpu
        << " CPU-based   target >= 1.85\n";
    out << "  2-thread speed-up, learning             " << r.speedupLearning << " wall, " << r.speedupLearningCpu
        << " CPU-based   target >= 1.85\n";
    out << std::setprecision(0) << "  main study, " << r.studySteps / 1e6 << "e6 robot steps on 2 threads:\n";
    out << std::setprecision(1) << "    projected (wall rates)                " << r.projectedStudySeconds2 << " s\n";
    out << "    projected (CPU time / 2)              " << r.projectedStudySeconds2Cpu << " s\n";
    out << "    floor allows                          " << r.floorStudySeconds2 << " s (floor + network "
        << r.floorPlusNetworkStudySeconds2 << " s)\n";
    out << std::setprecision(3) << "    ratio                                 " << r.studyRatio << " wall, "
        << r.studyRatioCpu << " CPU   target <= 1.2\n";
    out << std::setprecision(1) << "  (bench took " << r.seconds << " s)\n";
}

void printJson(const Report& r, std::ostream& out)
{
    out << std::setprecision(6) << std::defaultfloat;
    const auto timing = [&](const char* name, const Timing& t, const char* unit, const char* extra = "") {
        out << "  \"" << name << "\": {\"cpu_ns\": " << t.cpuNs << ", \"wall_ns\": " << t.wallNs << ", \"unit\": \""
            << unit << "\", \"units_per_repeat\": " << t.units << ", \"load_average\": " << t.load << extra << "},\n";
    };
    out << "{\n";
    out << "  \"world\": \"" << storage::kDefaultWorldProfile << "\",\n";
    out << "  \"hardware_threads\": " << r.hardwareThreads << ",\n";
    out << "  \"load_average_before\": " << r.loadBefore << ",\n";
    out << "  \"load_average_after\": " << r.loadAfter << ",\n";
    out << "  \"repeats\": " << r.harness.repeats << ",\n";
    out << "  \"min_seconds_per_repeat\": " << r.harness.minSecondsPerRepeat << ",\n";
    std::ostringstream floorExtra;
    floorExtra << std::setprecision(6) << ", \"contact_fraction\": " << r.floorContactFraction;
    timing("floor_step", r.floorStep, "control step", floorExtra.str().c_str());
    timing("floor_build", r.floorBuild, "trial");
    timing("network_step", r.networkStep, "9-6-2 hybrid network step (forward pass + plastic update)");
    std::ostringstream controlExtra;
    controlExtra << std::setprecision(6) << ", \"contact_fraction\": " << r.controlContactFraction;
    timing("control_step", r.controlStep, "control step (runTrial, LEARN, Mono-9)", controlExtra.str().c_str());
    timing("world_build", r.worldBuild, "trial");
    out << "  \"ratio_control_over_floor_plus_network\": " << r.ratioControlOverFloorPlusNetwork << ",\n";
    out << "  \"ratio_control_over_floor_plus_network_wall\": " << r.ratioControlOverFloorPlusNetworkWall << ",\n";
    out << "  \"generations\": {\n";
    for (std::size_t i = 0; i < r.generations.size(); ++i) {
        const GenerationResult& g = r.generations[i];
        const bool firstOfTask = i % 2 == 0;
        if (firstOfTask) out << "    \"" << g.task << "\": {\n      \"layout\": \"" << g.layout << "\",\n";
        out << "      \"threads_" << g.threads << "\": {\"robot_steps_per_s\": " << g.robotStepsPerSecond
            << ", \"robot_steps_per_cpu_s\": " << g.robotStepsPerCpuSecond
            << ", \"evaluations_per_s\": " << g.evaluationsPerSecond
            << ", \"trials_per_s\": " << 1e9 * g.trialsPerGeneration / g.timing.wallNs
            << ", \"generation_wall_ms\": " << g.timing.wallNs * 1e-6
            << ", \"generation_cpu_ms\": " << g.timing.cpuNs * 1e-6
            << ", \"minor_faults_per_trial\": " << g.minorFaultsPerTrial << ", \"load_average\": " << g.timing.load
            << "}";
        if (firstOfTask) {
            out << ",\n";
        } else {
            const double speedup = medianRatio(r.generations[i - 1].timing, {&g.timing}, false);
            const double speedupCpu = 2.0 * r.generations[i - 1].timing.cpuNs / g.timing.cpuNs;
            out << ",\n      \"speedup_2_threads\": " << speedup << ",\n      \"speedup_2_threads_cpu\": " << speedupCpu
                << "\n    }" << (i + 1 < r.generations.size() ? "," : "") << "\n";
        }
    }
    out << "  },\n";
    out << "  \"projection\": {\n";
    out << "    \"study_robot_steps\": " << r.studySteps << ",\n";
    out << "    \"projected_study_seconds_2_threads\": " << r.projectedStudySeconds2 << ",\n";
    out << "    \"projected_study_seconds_2_threads_cpu\": " << r.projectedStudySeconds2Cpu << ",\n";
    out << "    \"floor_study_seconds_2_threads\": " << r.floorStudySeconds2 << ",\n";
    out << "    \"floor_plus_network_study_seconds_2_threads\": " << r.floorPlusNetworkStudySeconds2 << ",\n";
    out << "    \"ratio\": " << r.studyRatio << ",\n";
    out << "    \"ratio_cpu\": " << r.studyRatioCpu << "\n";
    out << "  },\n";
    out << "  \"targets\": {\"control_ratio_max\": 1.15, \"speedup_2_threads_min\": 1.85, \"study_ratio_max\": 1.2},\n";
    out << "  \"seconds\": " << r.seconds << "\n";
    out << "}\n";
}

}  // namespace bench

namespace bench {

long profileWorkload(const std::string& which, int repeats, double& checksum)
{
    long steps = 0;
    double sink = 0.0;
    if (which == "control") {
        const ControlWorkload control = makeControlWorkload();
        for (int r = 0; r < repeats; ++r) {
            sink += runControl(control);
            steps += control.steps();
        }
    } else if (which == "floor") {
        const ControlWorkload control = makeControlWorkload();
        std::vector<FloorTrial> trials;
        recordFloorTrials(control, trials);
        for (int r = 0; r < repeats; ++r) {
            const FloorStats stats = runFloor(trials, floorSettingsOf(benchWorld()));
            sink += stats.checksum;
            steps += stats.steps;
        }
    } else if (which == "solver-substeps" || which == "solver-iterations") {
        // One trial of the control workload at a corner of sim::kMaxSolverWork: the passes in substeps
        // (kMaxSolverWork / 2 × (1 + 1)) or in iterations (2 × (kMaxSolverWork / 4 + kMaxSolverWork / 4): the default
        // world's wheels need 2 substeps).
        ControlWorkload control = makeControlWorkload();
        control.controllers.resize(1);
        control.seeds.resize(1);
        sim::WorldConfig& world = control.context.world;
        const bool substeps = which == "solver-substeps";
        world.physicsSubsteps = substeps ? sim::kMaxSolverWork / 2 : 2;
        world.velocityIterations = substeps ? 1 : sim::kMaxSolverWork / 4;
        world.positionIterations = world.velocityIterations;
        world.validate();
        for (int r = 0; r < repeats; ++r) {
            sink += runControl(control);
            steps += control.steps();
        }
    } else if (which == "network") {
        NetworkWorkload network = makeNetworkWorkload();
        for (int r = 0; r < repeats; ++r) {
            sink += runNetwork(network, 16000);
            steps += 16000;
        }
    } else if (which == "hash") {
        // Every workload of the suite's trials (LEARN with Mono-9, PHOTO-obs with L1+L2, PHOTO-free with L1), in
        // spec-v2 (sim::WorldConfig's defaults, so the checksum stays comparable across the default switch) and in
        // worlds that take the other collision paths: `halt` steps, `slide`, two physics substeps, sensor and motor
        // noise.
        const ControlWorkload control = makeControlWorkload();
        std::vector<sim::WorldConfig> worlds(5);
        worlds[1].haltSteps = 3;
        worlds[2].collisionMode = sim::CollisionMode::Slide;
        worlds[3].physicsSubsteps = 2;
        worlds[4].sensorNoise = 0.05;
        worlds[4].motorNoise = 0.1;
        TraceHash hash;
        for (std::size_t v = 0; v < worlds.size(); ++v) {
            for (const char* name : {controller::kMonoLayout, controller::kL1L2Layout, controller::kL1Layout}) {
                const controller::ControllerLayout layout = controller::paperLayout(name);
                common::Rng rng(31);
                for (int g = 0; g < 10; ++g) {
                    const controller::Controller ctrl =
                        controller::Controller::build(layout, randomGenome(layout, rng));
                    for (std::uint64_t seed : control.seeds) {
                        evolution::TrialContext context;
                        context.world = worlds[v];
                        context.task = std::string(name) == controller::kMonoLayout
                            ? evolution::defaultTask(evolution::TaskKind::Learning, 10)
                            : evolution::defaultTask(evolution::TaskKind::Phototaxis,
                                                     std::string(name) == controller::kL1Layout ? 0 : 10);
                        evolution::runTrial(ctrl, context, seed + static_cast<std::uint64_t>(g) + 1000 * v, &hash);
                        steps += context.task.steps;
                    }
                }
            }
        }
        sink = static_cast<double>(hash.value() >> 11);  // 53 bits, printed exactly
    } else {
        throw std::invalid_argument("--profile: expected control, floor, network or hash, got '" + which + "'");
    }
    checksum = sink;
    return steps;
}

}  // namespace bench
