// apps/bench/sim_bench.cpp: throughput of the world (one control step, one build) and of a bare Box2D floor.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/rng.h"
#include "sim/world.h"

namespace {

/// A simple wandering command: mostly forward with a slowly changing turn, like an evolved wanderer.
sim::WheelCommand wander(const sim::Readings& r, int k)
{
    const double turn = 0.3 * std::sin(0.05 * k);
    // Turn away from the nearer side when an obstacle sensor fires.
    if (r.ir[0] + r.ir[1] + r.ir[2] > 0.0)
        return r.ir[0] >= r.ir[2] ? sim::WheelCommand{0.8, -0.4} : sim::WheelCommand{-0.4, 0.8};
    return {0.9 - turn, 0.9 + turn};
}

/// (a) One control step with all sensing, sense() + step(), in the default 10-obstacle LEARN world.
/// A fresh world every 400 steps (one trial), built outside the timed region.
void BM_WorldControlStep(benchmark::State& state)
{
    sim::WorldConfig config;
    config.continuousPhysics = state.range(0) != 0;
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    std::uint64_t seed = 0;
    auto world = std::make_unique<sim::World>(config, seed, setup);
    int k = 0;
    long contacts = 0;
    for (auto _ : state) {
        const sim::Readings r = world->sense();
        const sim::StepEvents e = world->step(wander(r, k));
        contacts += e.collided ? 1 : 0;
        benchmark::DoNotOptimize(e);
        if (++k == 400) {
            state.PauseTiming();
            world = std::make_unique<sim::World>(config, ++seed, setup);
            k = 0;
            state.ResumeTiming();
        }
    }
    state.counters["contact_frac"] =
        benchmark::Counter(static_cast<double>(contacts), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WorldControlStep)->ArgName("toi")->Arg(1)->Arg(0);

/// (b) Building a world: validation, rejection sampling, the Box2D bodies and the first readings.
void BM_WorldBuild(benchmark::State& state)
{
    const sim::WorldConfig config;
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    std::uint64_t seed = 0;
    for (auto _ : state) {
        sim::World world(config, seed++, setup);
        benchmark::DoNotOptimize(world.pose());
    }
}
BENCHMARK(BM_WorldBuild);

/// A whole 400-step trial, build included, as the evolution's evaluator runs it. Note: a World holds
/// Box2D's 100 KB stack allocator inline, and glibc returns the freed block to the kernel when it ends
/// up at the top of the heap, so builds in a tight loop can pay page faults; see the sim report.
void BM_WorldTrial(benchmark::State& state)
{
    const sim::WorldConfig config;
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    std::uint64_t seed = 0;
    for (auto _ : state) {
        sim::World world(config, seed++, setup);
        for (int k = 0; k < 400; ++k) world.step(wander(world.sense(), k));
        benchmark::DoNotOptimize(world.pose());
    }
}
BENCHMARK(BM_WorldTrial)->Unit(benchmark::kMicrosecond);

/// Closest-hit ray cast for the floor benchmark.
class FloorRay : public b2RayCastCallback {
public:
    explicit FloorRay(const b2Fixture* ignore) : m_ignore(ignore) {}
    float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float fraction) override
    {
        if (f == m_ignore) return -1.0f;
        m_fraction = fraction;
        return fraction;
    }
    float m_fraction = 1.0f;

private:
    const b2Fixture* m_ignore;
};

/// (c) The floor: the same bodies built with Box2D directly (walls, 10 boxes in a grid, the robot),
/// one Step per 0.1 s control step with the same iterations, plus the same 5 ray casts (3 IR, 2 light).
/// None of the project's code: the robot steers by a fixed wandering velocity and bounces off nothing
/// but Box2D's solver. Arg: continuous physics (TOI) on or off.
void BM_Box2dFloorStep(benchmark::State& state)
{
    b2World world(b2Vec2(0.0f, 0.0f));
    world.SetAllowSleeping(false);
    world.SetContinuousPhysics(state.range(0) != 0);
    b2BodyDef staticDef;
    b2Body* walls = world.CreateBody(&staticDef);
    b2PolygonShape shape;
    shape.SetAsBox(5.0f, 70.0f, b2Vec2(-5.0f, 50.0f), 0.0f);
    walls->CreateFixture(&shape, 0.0f);
    shape.SetAsBox(5.0f, 70.0f, b2Vec2(105.0f, 50.0f), 0.0f);
    walls->CreateFixture(&shape, 0.0f);
    shape.SetAsBox(70.0f, 5.0f, b2Vec2(50.0f, -5.0f), 0.0f);
    walls->CreateFixture(&shape, 0.0f);
    shape.SetAsBox(70.0f, 5.0f, b2Vec2(50.0f, 105.0f), 0.0f);
    walls->CreateFixture(&shape, 0.0f);
    common::Rng rng(1);
    for (int i = 0; i < 10; ++i) {
        b2Body* box = world.CreateBody(&staticDef);
        const float cx = 15.0f + 17.5f * static_cast<float>(i % 5);
        const float cy = i < 5 ? 30.0f : 70.0f;
        shape.SetAsBox(static_cast<float>(rng.uniform(1.0, 3.0)), static_cast<float>(rng.uniform(1.0, 3.0)),
                       b2Vec2(cx, cy), static_cast<float>(rng.uniform(0.0, 3.14159)));
        box->CreateFixture(&shape, 0.0f);
    }
    b2BodyDef robotDef;
    robotDef.type = b2_dynamicBody;
    robotDef.fixedRotation = true;
    robotDef.position.Set(50.0f, 50.0f);
    b2Body* robot = world.CreateBody(&robotDef);
    b2CircleShape circle;
    circle.m_radius = 2.75f;
    b2Fixture* robotFixture = robot->CreateFixture(&circle, 1.0f);

    const b2Vec2 lights[2] = {b2Vec2(20.0f, 50.0f), b2Vec2(80.0f, 50.0f)};
    float heading = 0.3f;
    int k = 0;
    long contacts = 0;
    for (auto _ : state) {
        // Wander: turn slowly, and turn hard while something is close ahead.
        const b2Vec2 p = robot->GetPosition();
        float nearest = 1.0f;
        const float offsets[3] = {1.0f, 0.0f, -1.0f};
        for (float off : offsets) {
            const b2Vec2 dir(std::cos(heading + off), std::sin(heading + off));
            FloorRay ray(robotFixture);
            world.RayCast(&ray, p + 2.75f * dir, p + 6.75f * dir);
            nearest = std::min(nearest, ray.m_fraction);
        }
        for (const b2Vec2& light : lights) {
            FloorRay ray(robotFixture);
            world.RayCast(&ray, p + 2.75f * b2Vec2(std::cos(heading), std::sin(heading)), light);
            benchmark::DoNotOptimize(ray.m_fraction);
        }
        heading += nearest < 1.0f ? 0.6f : 0.1f * std::sin(0.05f * static_cast<float>(k));
        robot->SetLinearVelocity(18.0f * b2Vec2(std::cos(heading), std::sin(heading)));
        world.Step(0.1f, 8, 3);
        contacts += robot->GetContactList() != nullptr && robot->GetContactList()->contact->IsTouching() ? 1 : 0;
        ++k;
    }
    state.counters["contact_frac"] =
        benchmark::Counter(static_cast<double>(contacts), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Box2dFloorStep)->ArgName("toi")->Arg(1)->Arg(0);

/// The floor's world build: the same 15 bodies, no sampling.
void BM_Box2dFloorBuild(benchmark::State& state)
{
    for (auto _ : state) {
        b2World world(b2Vec2(0.0f, 0.0f));
        b2BodyDef staticDef;
        b2PolygonShape shape;
        for (int i = 0; i < 14; ++i) {
            b2Body* body = world.CreateBody(&staticDef);
            shape.SetAsBox(2.0f, 2.0f, b2Vec2(7.0f * static_cast<float>(i), 10.0f), 0.3f);
            body->CreateFixture(&shape, 0.0f);
        }
        b2BodyDef robotDef;
        robotDef.type = b2_dynamicBody;
        robotDef.position.Set(50.0f, 50.0f);
        b2CircleShape circle;
        circle.m_radius = 2.75f;
        world.CreateBody(&robotDef)->CreateFixture(&circle, 1.0f);
        benchmark::DoNotOptimize(world.GetBodyCount());
    }
}
BENCHMARK(BM_Box2dFloorBuild);

}  // namespace
