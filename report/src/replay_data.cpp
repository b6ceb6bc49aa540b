// report/replay_data.cpp: a recorded trial encoded for the page: columnar integer arrays, events, light moves.
#include "report/replay_data.h"

#include <array>
#include <cmath>

namespace report {

namespace {

/// v in units of 1/scale, rounded; a non-finite value becomes 0 (the page draws it as 0, never NaN).
long long quantise(double v, int scale)
{
    if (!std::isfinite(v)) return 0;
    return std::llround(v * scale);
}

/// A number rounded to 1/1000 for the scene's geometry (obstacles, lights, events).
double rounded(double v) { return std::isfinite(v) ? std::round(v * 1000.0) / 1000.0 : 0.0; }

nlohmann::json point(sim::Vec2 p) { return nlohmann::json::array({rounded(p.x), rounded(p.y)}); }

/// The label of one layer input slot: the external input's name or "<layer>.out<k>".
std::string inputLabel(const controller::ControllerLayout& layout, const controller::InputSource& source)
{
    if (source.kind == controller::InputSource::Kind::External) return evolution::externalInputName(source.index);
    return layout.layers[static_cast<std::size_t>(source.layer)].name + ".out" + std::to_string(source.index);
}

}  // namespace

nlohmann::json replayJson(const evolution::TraceRecording& rec, const controller::Controller& ctrl,
                          const ReplayInfo& info)
{
    using nlohmann::json;
    const std::vector<evolution::TraceStep>& steps = rec.steps;
    json r;
    r["label"] = info.label;
    r["folder"] = info.folder;
    r["run"] = info.run;
    r["trial"] = info.trial;
    r["seed"] = std::to_string(info.seed);  // 64-bit: a JavaScript number would round it
    r["fitness"] = std::isfinite(info.fitness) ? json(info.fitness) : json(nullptr);
    r["target"] = static_cast<int>(rec.target);
    r["controlPeriod"] = rec.world.controlPeriod;
    r["steps"] = steps.size();
    r["scale"] = kValueScale;
    r["poseScale"] = kPoseScale;
    r["world"] = {
        {"width", rec.world.arenaWidth},        {"height", rec.world.arenaHeight},
        {"robotRadius", rec.world.robotRadius}, {"touchRadius", rec.world.robotRadius + rec.world.touchMargin},
        {"irAngle", rec.world.irAngle},         {"irRange", rec.world.irRange}};
    json obstacles = json::array();
    for (const sim::Obstacle& o : rec.obstacles)
        obstacles.push_back(
            {rounded(o.centre.x), rounded(o.centre.y), rounded(o.halfWidth), rounded(o.halfHeight), rounded(o.angle)});
    r["obstacles"] = std::move(obstacles);
    r["start"] = {rounded(rec.start.x), rounded(rec.start.y), rounded(rec.start.heading)};
    r["startLights"] = {point(rec.startLights[0]), point(rec.startLights[1])};
    json names = json::array();
    for (int i = 0; i < controller::kExternalInputCount; ++i) names.push_back(evolution::externalInputName(i));
    r["inputNames"] = std::move(names);

    json x = json::array(), y = json::array(), heading = json::array(), left = json::array(), right = json::array();
    json driving = json::array(), collided = json::array();
    json ext = json::array();
    for (int i = 0; i < controller::kExternalInputCount; ++i) ext.push_back(json::array());
    json events = json::array(), lightMoves = json::array();
    std::array<sim::Vec2, 2> lights = rec.startLights;
    int right_ = 0, wrong = 0;
    for (const evolution::TraceStep& s : steps) {
        x.push_back(quantise(s.pose.x, kPoseScale));
        y.push_back(quantise(s.pose.y, kPoseScale));
        heading.push_back(quantise(s.pose.heading, kValueScale));
        left.push_back(quantise(s.left, kValueScale));
        right.push_back(quantise(s.right, kValueScale));
        driving.push_back(s.drivingLayer);
        collided.push_back(s.events.collided ? 1 : 0);
        for (std::size_t i = 0; i < s.external.size(); ++i) ext[i].push_back(quantise(s.external[i], kValueScale));
        const json where = {rounded(s.pose.x), rounded(s.pose.y)};
        if (s.events.newCollision) events.push_back({s.step, "c", where[0], where[1], 0});
        // Touches as counted (LEARN); PHOTO reports "in reach" on every step and counts nothing.
        const int light = static_cast<int>(s.events.touchedLight);
        if (s.rightTouches > right_) events.push_back({s.step, "r", where[0], where[1], light});
        if (s.wrongTouches > wrong) events.push_back({s.step, "w", where[0], where[1], light});
        right_ = s.rightTouches;
        wrong = s.wrongTouches;
        if (s.lights[0].x != lights[0].x || s.lights[0].y != lights[0].y || s.lights[1].x != lights[1].x ||
            s.lights[1].y != lights[1].y) {
            lightMoves.push_back({s.step, quantise(s.lights[0].x, kPoseScale), quantise(s.lights[0].y, kPoseScale),
                                  quantise(s.lights[1].x, kPoseScale), quantise(s.lights[1].y, kPoseScale)});
            lights = s.lights;
        }
    }
    r["x"] = std::move(x);
    r["y"] = std::move(y);
    r["heading"] = std::move(heading);
    r["left"] = std::move(left);
    r["right"] = std::move(right);
    r["driving"] = std::move(driving);
    r["collided"] = std::move(collided);
    r["ext"] = std::move(ext);
    r["events"] = std::move(events);
    r["lightMoves"] = std::move(lightMoves);

    const controller::ControllerLayout& layout = ctrl.layout();
    json layers = json::array();
    for (std::size_t k = 0; k < layout.layers.size(); ++k) {
        const controller::LayerSpec& spec = layout.layers[k];
        const controller::Network& net = ctrl.networks()[k];
        json L;
        L["name"] = spec.name;
        L["inputs"] = spec.shape.inputs;
        L["hidden"] = spec.shape.hidden;
        L["outputs"] = spec.shape.outputs;
        L["bias"] = spec.shape.bias;
        json labels = json::array();
        for (const controller::InputSource& source : spec.inputs) labels.push_back(inputLabel(layout, source));
        L["inputLabels"] = std::move(labels);
        // Weights after step 1 as recorded (the fixed ones never change; the plastic ones follow below).
        json weights = json::array();
        for (std::size_t m = 0; m < 2; ++m) {
            const std::vector<double> none;
            const std::vector<double>& w = k < rec.weights.size() ? rec.weights[k][m] : none;
            if (w.empty()) {
                weights.push_back(nullptr);
                continue;
            }
            json flat = json::array();
            for (double v : w) flat.push_back(quantise(v, kValueScale));
            weights.push_back(std::move(flat));
        }
        L["weights"] = std::move(weights);
        json plasticIndex = json::array({json::array(), json::array()});
        json plastic = json::array();
        std::size_t p = 0;
        for (int m = 0; m < 2; ++m) {
            for (int offset : controller::plasticSynapseOffsets(net, m)) {
                plasticIndex[static_cast<std::size_t>(m)].push_back(offset);
                json series = json::array();
                for (const evolution::TraceStep& s : steps)
                    series.push_back(p < s.plasticWeights[k].size() ? quantise(s.plasticWeights[k][p], kValueScale)
                                                                    : 0);
                plastic.push_back({{"m", m}, {"i", offset}, {"w", std::move(series)}});
                ++p;
            }
        }
        L["plasticIndex"] = std::move(plasticIndex);
        L["plastic"] = std::move(plastic);
        json units = {{"input", json::array()}, {"hidden", json::array()}, {"output", json::array()}};
        const auto columns = [&](const char* key, int count, auto member) {
            for (int u = 0; u < count; ++u) {
                json series = json::array();
                for (const evolution::TraceStep& s : steps) {
                    const std::vector<double>& values = (s.*member)[k];
                    series.push_back(static_cast<std::size_t>(u) < values.size()
                                         ? quantise(values[static_cast<std::size_t>(u)], kValueScale)
                                         : 0);
                }
                units[key].push_back(std::move(series));
            }
        };
        columns("input", spec.shape.inputs, &evolution::TraceStep::layerInputs);
        columns("hidden", spec.shape.hidden, &evolution::TraceStep::layerHidden);
        columns("output", spec.shape.outputs, &evolution::TraceStep::layerOutputs);
        L["units"] = std::move(units);
        bool anyPlastic = false;
        json mean = json::array();
        for (const evolution::TraceStep& s : steps) {
            const std::optional<double>& w = s.meanPlasticWeight[k];
            anyPlastic = anyPlastic || w.has_value();
            mean.push_back(w ? quantise(*w, kValueScale) : 0);
        }
        L["meanPlastic"] = anyPlastic ? std::move(mean) : json(nullptr);
        layers.push_back(std::move(L));
    }
    r["layers"] = std::move(layers);
    return r;
}

}  // namespace report
