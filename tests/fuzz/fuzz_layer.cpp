// tests/fuzz/fuzz_layer.cpp: libFuzzer target for layer files (layer-<name>.json, evolve --base-layers).
// Property: parseLayer accepts or throws common::Error; an accepted layer decodes, steps with outputs in
// [-1, 1], and reads back unchanged from what it writes.
#include <cmath>
#include <vector>

#include "common/rng.h"
#include "controller/network.h"
#include "fuzz_common.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    storage::LayerFile file;
    if (!fuzz::accepts([&] { file = storage::parseLayer(fuzz::text(data, size), "fuzz.json"); })) return 0;

    controller::Network net;
    fuzz::require(fuzz::accepts([&] { net = controller::Network::decode(file.genome); }),
                  "an accepted layer does not decode");
    controller::NetworkState state = controller::makeState(net);
    common::Rng rng(size);
    controller::resetLife(net, state, rng);
    std::vector<double> inputs(static_cast<std::size_t>(file.genome.shape.inputs), 0.5);
    for (int t = 0; t < 3; ++t) {
        controller::step(net, state, inputs);
        for (Eigen::Index k = 0; k < state.output.size(); ++k)
            fuzz::require(std::fabs(state.output[k]) <= 1.0, "a layer output outside [-1, 1]");
    }

    const nlohmann::json written = storage::toJson(file);
    storage::LayerFile again;
    fuzz::require(fuzz::accepts([&] { again = storage::layerFromJson(written, "written"); }),
                  "an accepted layer does not read back");
    fuzz::require(storage::toJson(again) == written, "an accepted layer changes on a round trip");
    return 0;
}
