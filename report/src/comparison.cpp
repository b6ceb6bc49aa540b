// report/comparison.cpp: stage matching, Holm's correction, the "differs in" list and derived labels.
#include "report/comparison.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>

namespace report {

namespace {

using nlohmann::json;

/// Array elements are named by their "name" when every one has a distinct one (stages, retests), so a stage
/// inserted in one experiment does not shift every later key.
bool namedElements(const json& array)
{
    if (!array.is_array() || array.empty()) return false;
    std::set<std::string> names;
    for (const json& e : array) {
        if (!e.is_object() || !e.contains("name") || !e.at("name").is_string()) return false;
        if (!names.insert(e.at("name").get<std::string>()).second) return false;
    }
    return true;
}

const char* kAbsent = "(none)";
const char* kPresent = "(present)";

void flatten(const json& value, const std::string& path, std::vector<std::pair<std::string, std::string>>& out)
{
    if (value.is_object() && !value.empty()) {
        for (const auto& [key, child] : value.items()) flatten(child, path.empty() ? key : path + "." + key, out);
    } else if (namedElements(value)) {
        // The element itself is a leaf too, so one only one side has is a single difference (differsIn).
        for (const json& e : value) {
            const std::string named = path + "[" + e.at("name").get<std::string>() + "]";
            out.emplace_back(named, kPresent);
            flatten(e, named, out);
        }
    } else {
        out.emplace_back(path, value.dump());
    }
}

std::string shortKey(const std::string& key)
{
    const std::size_t dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

int MatchedStage::present() const
{
    return static_cast<int>(std::count_if(stageOf.begin(), stageOf.end(), [](int k) { return k >= 0; }));
}

std::vector<MatchedStage> matchStages(const std::vector<std::vector<StageKey>>& stages)
{
    std::vector<MatchedStage> matched;
    std::vector<int> occurrence;  // per matched stage: which repeat of its key it is (0: the first)
    for (std::size_t f = 0; f < stages.size(); ++f) {
        std::map<std::pair<std::string, std::string>, int> seen;
        for (std::size_t k = 0; k < stages[f].size(); ++k) {
            const StageKey& key = stages[f][k];
            const int n = seen[{key.name, key.task}]++;
            std::size_t m = 0;
            while (m < matched.size() &&
                   !(matched[m].name == key.name && matched[m].task == key.task && occurrence[m] == n))
                ++m;
            if (m == matched.size()) {
                matched.push_back({key.name, key.task, std::vector<int>(stages.size(), -1)});
                occurrence.push_back(n);
            }
            matched[m].stageOf[f] = static_cast<int>(k);
        }
    }
    return matched;
}

std::vector<double> holmAdjust(const std::vector<double>& p)
{
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (!std::isnan(p[i])) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
    std::vector<double> adjusted(p.size(), std::nan(""));
    const std::size_t m = order.size();
    double running = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
        running = std::max(running, std::min(1.0, p[order[i]] * static_cast<double>(m - i)));
        adjusted[order[i]] = running;
    }
    return adjusted;
}

std::vector<std::pair<std::string, std::string>> flattenExperiment(const json& experiment)
{
    std::vector<std::pair<std::string, std::string>> out;
    if (!experiment.is_object()) return out;
    for (const auto& [key, child] : experiment.items())
        if (key != "description") flatten(child, key, out);
    return out;
}

std::vector<Difference> differsIn(const json& control, const json& other)
{
    std::map<std::string, std::pair<std::string, std::string>> both;
    for (const auto& [key, text] : flattenExperiment(control)) both[key] = {text, kAbsent};
    for (const auto& [key, text] : flattenExperiment(other)) {
        auto [at, added] = both.try_emplace(key, kAbsent, text);
        if (!added) at->second.second = text;
    }
    // A stage (or re-test) only one side has is one line, not one per key inside it.
    std::vector<std::string> whole;
    for (const auto& [key, values] : both)
        if ((values.first == kPresent) != (values.second == kPresent)) whole.push_back(key);
    const auto inside = [&](const std::string& key) {
        for (const std::string& w : whole)
            if (key.size() > w.size() && key.compare(0, w.size(), w) == 0 &&
                (key[w.size()] == '.' || key[w.size()] == '['))
                return true;
        return false;
    };
    std::vector<Difference> out;
    for (const auto& [key, values] : both)
        if (values.first != values.second && !inside(key)) out.push_back({key, values.first, values.second});
    return out;
}

std::vector<std::string> derivedLabels(const std::vector<json>& experiments, const std::vector<std::string>& dirs)
{
    const std::size_t n = experiments.size();
    std::vector<std::string> base(n), labels(n);
    for (std::size_t i = 0; i < n; ++i) {
        const json& e = experiments[i];
        const std::string name = e.is_object() ? e.value("name", std::string("?")) : "?";
        const std::string id = e.is_object() ? e.value("id", std::string()) : "";
        base[i] = name + (id.empty() ? "" : " (" + id + ")");
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::size_t> group;
        for (std::size_t j = 0; j < n; ++j)
            if (base[j] == base[i]) group.push_back(j);
        labels[i] = base[i];
        if (group.size() < 2) continue;
        // The keys on which the folders sharing this name do not all agree.
        std::vector<std::map<std::string, std::string>> flat;
        std::set<std::string> keys;
        for (std::size_t j : group) {
            flat.emplace_back();
            for (const auto& [key, text] : flattenExperiment(experiments[j])) {
                flat.back()[key] = text;
                keys.insert(key);
            }
        }
        const std::size_t self = static_cast<std::size_t>(std::find(group.begin(), group.end(), i) - group.begin());
        std::vector<std::string> parts;
        for (const std::string& key : keys) {
            std::set<std::string> values;
            for (const auto& m : flat) values.insert(m.count(key) ? m.at(key) : kAbsent);
            if (values.size() < 2) continue;
            const auto mine = flat[self].find(key);
            parts.push_back(shortKey(key) + "=" + (mine == flat[self].end() ? kAbsent : mine->second));
        }
        for (std::size_t p = 0; p < parts.size() && p < 3; ++p) labels[i] += " " + parts[p];
        if (parts.size() > 3) labels[i] += " …";
    }
    // Equal labels left (the same configuration twice, or the first three differences equal): the folder's name,
    // then the position.
    for (int pass = 0; pass < 2; ++pass) {
        const std::vector<std::string> before = labels;
        for (std::size_t i = 0; i < n; ++i) {
            if (std::count(before.begin(), before.end(), before[i]) < 2) continue;
            if (pass == 0) {
                std::string dir = i < dirs.size() ? dirs[i] : std::string();
                while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
                labels[i] += " [" + std::filesystem::path(dir).filename().string() + "]";
            } else {
                labels[i] += " #" + std::to_string(i + 1);
            }
        }
    }
    return labels;
}

}  // namespace report
