// sim/src/placement_stress.cpp: placement failures counted over many layouts and relocations.
#include "sim/placement_stress.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "placement.h"

namespace sim {

namespace {

constexpr int kChain = 8;  // relocations in a row, each on the light just placed

/// A robot centre with its rim touching the middle of side `side` (0..3) of `o`, kept inside the arena.
Vec2 againstObstacle(const Obstacle& o, int side, double radius, const WorldConfig& config)
{
    const double c = std::cos(o.angle);
    const double s = std::sin(o.angle);
    // Local outward normal of the side and its distance from the centre.
    const double lx = side == 0 ? 1.0 : side == 1 ? -1.0 : 0.0;
    const double ly = side == 2 ? 1.0 : side == 3 ? -1.0 : 0.0;
    const double reach = (side < 2 ? o.halfWidth : o.halfHeight) + radius;
    const double x = o.centre.x + reach * (c * lx - s * ly);
    const double y = o.centre.y + reach * (s * lx + c * ly);
    return {std::clamp(x, radius, config.arenaWidth - radius), std::clamp(y, radius, config.arenaHeight - radius)};
}

}  // namespace

PlacementStress placementStress(const WorldConfig& config, long long layouts, std::uint64_t seed)
{
    config.validate();
    PlacementStress out;
    const double r = config.robotRadius;
    for (long long i = 0; i < layouts; ++i) {
        const std::uint64_t layoutSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(i)});
        ++out.layouts;
        detail::Layout layout;
        try {
            layout = detail::placeLayout(config, layoutSeed, std::nullopt, std::nullopt, std::nullopt);
        } catch (const common::Error&) {
            ++out.failures;
            continue;
        }
        if (layout.redraws > 0) ++out.layoutRetries;

        common::Rng rng(common::deriveSeed({layoutSeed, detail::kRelocationStream}));
        common::Rng sides(common::deriveSeed({layoutSeed, 4}));
        auto relocate = [&](Vec2 robot) {
            ++out.relocations;
            const detail::Relocation moved =
                detail::relocateLights(config, layout.obstacles, robot, layout.lights, rng);
            if (moved.retries > detail::kRelocationLevels) {
                ++out.relocationFallbacks;
            } else if (moved.retries > 0) {
                ++out.relocationRetries;
            }
            return moved.lights;
        };
        const double w = config.arenaWidth;
        const double h = config.arenaHeight;
        for (const Vec2 p : {Vec2{r, r}, Vec2{w - r, r}, Vec2{r, h - r}, Vec2{w - r, h - r}, Vec2{0.5 * w, 0.5 * h}})
            relocate(p);  // the four corners and the centre
        for (const Obstacle& o : layout.obstacles) {
            relocate(againstObstacle(o, static_cast<int>(sides.nextU64() % 4), r, config));
        }
        relocate(layout.lights[0]);
        relocate(layout.lights[1]);
        Vec2 robot{layout.robot.x, layout.robot.y};
        for (int k = 0; k < kChain; ++k) robot = relocate(robot)[static_cast<std::size_t>(k % 2)];
    }
    return out;
}

}  // namespace sim
