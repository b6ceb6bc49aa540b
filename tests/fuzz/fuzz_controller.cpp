// tests/fuzz/fuzz_controller.cpp: libFuzzer target for controller files (stage-<k>-best.json, best.json,
// replay's input). Property: parseController accepts or throws common::Error; what it accepts builds, runs
// a few steps with wheel commands in [-1, 1], and reads back unchanged from what it writes.
#include <cmath>
#include <vector>

#include "common/rng.h"
#include "controller/layered_controller.h"
#include "fuzz_common.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    storage::ControllerFile file;
    if (!fuzz::accepts([&] { file = storage::parseController(fuzz::text(data, size), "fuzz.json"); })) return 0;

    controller::Controller ctrl;
    fuzz::require(
        fuzz::accepts([&] { ctrl = controller::Controller::build(file.layout, file.genome, file.plasticity); }),
        "an accepted controller does not build");
    controller::ControllerState state = controller::makeState(ctrl);
    common::Rng rng(size);
    controller::resetLife(ctrl, state, rng);
    std::vector<double> external(static_cast<std::size_t>(file.layout.externalInputs), 0.0);
    for (int t = 0; t < 4; ++t) {
        for (std::size_t i = 0; i < external.size(); ++i) external[i] = static_cast<double>((t + i) % 3) * 0.5;
        const controller::ControlOutput out = controller::step(ctrl, state, external);
        fuzz::require(std::fabs(out.left) <= 1.0 && std::fabs(out.right) <= 1.0, "a wheel command outside [-1, 1]");
        fuzz::require(out.drivingLayer >= 0 && out.drivingLayer < static_cast<int>(file.layout.layers.size()),
                      "the driving layer is not a layer");
    }

    const nlohmann::json written = storage::toJson(file);
    storage::ControllerFile again;
    fuzz::require(fuzz::accepts([&] { again = storage::controllerFromJson(written, "written"); }),
                  "an accepted controller does not read back");
    fuzz::require(storage::toJson(again) == written, "an accepted controller changes on a round trip");
    return 0;
}
