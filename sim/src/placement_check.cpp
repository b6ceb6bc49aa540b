// sim/src/placement_check.cpp: placement failures over many layouts and relocations (criterion (d)).
#include "sim/placement_check.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "common/error.h"
#include "common/rng.h"
#include "placement.h"

namespace sim {

namespace {

// Relocations use a stream of their own (layouts are World's own: detail::placeLayout from the same seed).
constexpr std::uint64_t kRelocationCheckStream = 7;

} // namespace

PlacementCheck checkPlacement(const WorldConfig& config, std::uint64_t seed, int layouts, int relocationsPerLayout)
{
    // Placement no longer throws on bad luck (detail::placeLayout redraws a layout, detail::relocateLights
    // retries a relocation): a "failure" here is a first draw that gave up, what used to end the job.
    config.validate();
    PlacementCheck check;
    const auto failed = [&check](const std::string& what, int& counter) {
        ++counter;
        if (check.firstFailure.empty()) check.firstFailure = what;
    };
    for (int i = 0; i < layouts; ++i) {
        const std::uint64_t worldSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(i)});
        ++check.layouts;
        detail::Layout layout;
        try {
            layout = detail::placeLayout(config, worldSeed, std::nullopt, std::nullopt, std::nullopt);
        } catch (const common::Error& e) {
            failed(e.what(), check.layoutFailures);
            continue;
        }
        if (layout.redraws > 0)
            failed("layout " + std::to_string(i) + ": the first draw found no room (redrawn " +
                       std::to_string(layout.redraws) + " times)",
                   check.layoutFailures);
        std::array<Vec2, 2> lights = layout.lights;
        common::Rng relocation(common::deriveSeed({worldSeed, kRelocationCheckStream}));
        const double reach = config.robotRadius + config.touchMargin;
        for (int k = 0; k < relocationsPerLayout; ++k) {
            // A relocation happens at a touch: the robot's centre is within reach of the touched light.
            const Vec2 touched = lights[relocation.uniform() < 0.5 ? 0 : 1];
            const double angle = relocation.uniform(0.0, 2.0 * std::numbers::pi);
            const Vec2 robot{touched.x + reach * std::cos(angle), touched.y + reach * std::sin(angle)};
            ++check.relocations;
            const detail::Relocation moved = detail::relocateLights(config, layout.obstacles, robot, layout.lights, relocation);
            if (moved.retries > 0)
                failed("layout " + std::to_string(i) + ", relocation " + std::to_string(k) +
                           ": the first draw found no room (placed by a relaxed retry)",
                       check.relocationFailures);
            lights = moved.lights;
        }
    }
    return check;
}

} // namespace sim
