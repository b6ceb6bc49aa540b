// apps/replay/trace.cpp: a recorded trial written as CSV.
#include "trace.h"

#include <cstdio>

#include "common/number_text.h"
#include "storage/csv.h"

namespace replay {

namespace {

std::string number(double value) { return common::shortestNumber(value); }

}  // namespace

std::vector<std::string> traceColumns(const TraceRecording& recording)
{
    std::vector<std::string> columns{"time", "x", "y", "heading", "left", "right", "driving_layer"};
    for (int i = 0; i < controller::kExternalInputCount; ++i) columns.emplace_back(evolution::externalInputName(i));
    for (std::size_t k = 0; k < recording.layerNames.size(); ++k)
        for (int o = 0; o < recording.layerOutputCounts[k]; ++o)
            columns.push_back(recording.layerNames[k] + "_out" + std::to_string(o));
    for (const std::string& name : recording.layerNames) columns.push_back(name + "_mean_plastic_w");
    for (const char* name :
         {"right_touches", "wrong_touches", "collisions", "light_a_x", "light_a_y", "light_b_x", "light_b_y"})
        columns.emplace_back(name);
    return columns;
}

std::string traceCsv(const TraceRecording& recording)
{
    std::string csv;
    const std::vector<std::string> columns = traceColumns(recording);
    // Layer names come from the controller file: quoted by the CSV rules if they hold a comma, quote or line break.
    for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + storage::csvField(columns[i]);
    csv += '\n';
    for (const TraceStep& s : recording.steps) {
        std::vector<std::string> cells{
            number(s.step * recording.world.controlPeriod),
            number(s.pose.x),
            number(s.pose.y),
            number(s.pose.heading),
            number(s.left),
            number(s.right),
            storage::csvField(recording.layerNames[static_cast<std::size_t>(s.drivingLayer)])};
        for (double value : s.external) cells.push_back(number(value));
        for (const std::vector<double>& outputs : s.layerOutputs)
            for (double value : outputs) cells.push_back(number(value));
        for (const std::optional<double>& w : s.meanPlasticWeight) cells.push_back(w ? number(*w) : "");
        cells.push_back(std::to_string(s.rightTouches));
        cells.push_back(std::to_string(s.wrongTouches));
        cells.push_back(std::to_string(s.collisions));
        for (const sim::Vec2& light : s.lights) {
            cells.push_back(number(light.x));
            cells.push_back(number(light.y));
        }
        for (std::size_t i = 0; i < cells.size(); ++i) csv += (i ? "," : "") + cells[i];
        csv += '\n';
    }
    return csv;
}

}  // namespace replay
