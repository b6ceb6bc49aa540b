// sim/src/placement_check.cpp: placement failures over many layouts and relocations (criterion (d)).
#include "sim/placement_check.h"

#include <cmath>
#include <numbers>
#include <optional>

#include "common/error.h"
#include "common/rng.h"
#include "placement.h"

namespace sim {

namespace {

// The placement stream tag of World (world.cpp, kPlacementStream), so layout i here is the layout a World built
// from deriveSeed({seed, i}) would draw; relocations use a stream of their own.
constexpr std::uint64_t kPlacementStream = 1;
constexpr std::uint64_t kRelocationCheckStream = 7;

} // namespace

PlacementCheck checkPlacement(const WorldConfig& config, std::uint64_t seed, int layouts, int relocationsPerLayout)
{
    config.validate();
    PlacementCheck check;
    const auto failed = [&check](const common::Error& e, int& counter) {
        ++counter;
        if (check.firstFailure.empty()) check.firstFailure = e.what();
    };
    for (int i = 0; i < layouts; ++i) {
        const std::uint64_t worldSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(i)});
        common::Rng placement(common::deriveSeed({worldSeed, kPlacementStream}));
        ++check.layouts;
        std::vector<Obstacle> obstacles;
        std::array<Vec2, 2> lights{};
        try {
            obstacles = detail::placeObstacles(config, placement);
            lights = detail::placeLights(config, obstacles, std::nullopt, placement);
            detail::placeRobot(config, obstacles, lights, placement);
        } catch (const common::Error& e) {
            failed(e, check.layoutFailures);
            continue;
        }
        common::Rng relocation(common::deriveSeed({worldSeed, kRelocationCheckStream}));
        const double reach = config.robotRadius + config.touchMargin;
        for (int k = 0; k < relocationsPerLayout; ++k) {
            // A relocation happens at a touch: the robot's centre is within reach of the touched light.
            const Vec2 touched = lights[relocation.uniform() < 0.5 ? 0 : 1];
            const double angle = relocation.uniform(0.0, 2.0 * std::numbers::pi);
            const Vec2 robot{touched.x + reach * std::cos(angle), touched.y + reach * std::sin(angle)};
            ++check.relocations;
            try {
                lights = detail::placeLights(config, obstacles, robot, relocation);
            } catch (const common::Error& e) {
                failed(e, check.relocationFailures);
                break;  // the trial would have ended here
            }
        }
    }
    return check;
}

} // namespace sim
