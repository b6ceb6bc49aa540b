// study/src/reference_search.cpp: scoring the candidate weights of the searching follower and the skirting layer.
#include "study/reference_search.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

#include "controller/paper_layouts.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "study/reference_scores.h"

namespace study {

namespace {

struct Row {
    std::string what;
    double mean = 0.0;
    double worstOf5 = 0.0;
};

evolution::ReferenceController custom(const std::string& layoutName, std::vector<controller::LayerGenome> layers)
{
    evolution::ReferenceController reference;
    reference.name = "candidate";
    reference.layoutName = layoutName;
    reference.layout = controller::paperLayout(layoutName);
    reference.genome.layers = std::move(layers);
    return reference;
}

void table(std::ostringstream& out, const char* title, std::vector<Row> rows)
{
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Row& a, const Row& b) { return a.mean + a.worstOf5 > b.mean + b.worstOf5; });
    out << title << " (" << rows.size() << " candidates, best first by mean + worst-of-5):\n";
    char line[256];
    for (const Row& r : rows) {
        std::snprintf(line, sizeof line, "  %-56s mean %.4f  worst-of-5 %.4f\n", r.what.c_str(), r.mean, r.worstOf5);
        out << line;
    }
    out << "  chosen: " << rows.front().what << "\n";
}

}  // namespace

std::string referenceSearch(const evolution::ExperimentConfig& experiment, int obstacles, int trials,
                            std::uint64_t seed, int threads)
{
    const evolution::TrialContext context =
        evolution::trialContext(experiment, evolution::defaultTask(evolution::TaskKind::Phototaxis, obstacles));
    std::ostringstream out;
    out << "reference search on PHOTO with " << obstacles << " obstacles, " << trials << " trials from deriveSeed({"
        << seed << ", t})\n";
    const auto score = [&](const evolution::ReferenceController& reference) {
        const evolution::TrialScore s =
            scoreReference(reference, experiment.plasticity, context, trials, seed, threads);
        return std::make_pair(s.mean, s.worstOf5Mean);
    };
    {
        const auto [m, w] = score(evolution::referenceController("follower"));
        const auto [m2, w2] = score(evolution::referenceController("follower-avoid"));
        char line[256];
        std::snprintf(line, sizeof line,
                      "  for scale: follower mean %.4f worst-of-5 %.4f; follower-avoid %.4f / %.4f\n", m, w, m2, w2);
        out << line;
    }
    std::vector<Row> rows;
    std::vector<evolution::SkirtingParams> skirting = evolution::skirtingCandidates();
    for (const evolution::SkirtingParams& p : skirting) {
        const auto [m, w] =
            score(custom(controller::kL1L2Layout, {evolution::followerLayer(), evolution::skirtingLayer(p)}));
        rows.push_back({evolution::describe(p), m, w});
    }
    const std::vector<Row> skirtRows = rows;
    table(out, "skirting layer over the follower", rows);
    std::size_t bestSkirt = 0;
    for (std::size_t i = 1; i < skirtRows.size(); ++i)
        if (skirtRows[i].mean + skirtRows[i].worstOf5 > skirtRows[bestSkirt].mean + skirtRows[bestSkirt].worstOf5)
            bestSkirt = i;
    const controller::LayerGenome skirt = evolution::skirtingLayer(skirting[bestSkirt]);

    // The searcher's job is the trial where the follower spins for ever (the target hidden, or the robot trapped),
    // which shows in LEARN: each candidate is also scored as the oracle (told the target) over the chosen skirting
    // layer, and the candidates are ranked by that oracle's worst-of-5, the ceiling criterion (b) rests on.
    const evolution::TrialContext learn =
        evolution::trialContext(experiment, evolution::defaultTask(evolution::TaskKind::Learning, obstacles));
    struct SearchRow {
        std::string what;
        double photoMean, photoWorst, learnMean, learnWorst;
    };
    std::vector<SearchRow> searchRows;
    const auto oracleOf = [&](controller::LayerGenome l1) {
        evolution::ReferenceController oracle = custom(controller::kL1L2Layout, {std::move(l1), skirt});
        oracle.conditional = evolution::ConditionalSource::TrueTarget;
        const evolution::TrialScore s = scoreReference(oracle, experiment.plasticity, learn, trials, seed, threads);
        return std::make_pair(s.mean, s.worstOf5Mean);
    };
    {
        const auto [lm, lw] = oracleOf(evolution::followerLayer());
        char line[256];
        std::snprintf(line, sizeof line,
                      "  for scale: the oracle on the follower and that layer, LEARN mean %.3f "
                      "worst-of-5 %.3f\n",
                      lm, lw);
        out << line;
    }
    for (const evolution::SearchingParams& p : evolution::searchingCandidates()) {
        const auto [m, w] = score(custom(controller::kL1Layout, {evolution::searchingFollowerLayer(p)}));
        const auto [lm, lw] = oracleOf(evolution::searchingFollowerLayer(p));
        searchRows.push_back({evolution::describe(p), m, w, lm, lw});
    }
    std::stable_sort(searchRows.begin(), searchRows.end(),
                     [](const SearchRow& a, const SearchRow& b) { return a.learnWorst > b.learnWorst; });
    out << "searching follower (" << searchRows.size()
        << " candidates; PHOTO as L1 alone, LEARN as the oracle over that layer; best first by the LEARN "
           "worst-of-5):\n";
    for (const SearchRow& r : searchRows) {
        char line[256];
        std::snprintf(line, sizeof line, "  %-40s PHOTO %.4f / %.4f  LEARN oracle %.3f / %.3f\n", r.what.c_str(),
                      r.photoMean, r.photoWorst, r.learnMean, r.learnWorst);
        out << line;
    }
    out << "  chosen: " << searchRows.front().what << "\n";
    return out.str();
}

std::vector<std::pair<std::string, storage::LayerFile>> referenceLayerFiles()
{
    const controller::ControllerLayout full = controller::l1l2l3Layout();
    const controller::ControllerLayout l1l2 = controller::l1l2Layout();
    const controller::ControllerLayout l1 = controller::l1Layout();
    const auto file = [](const controller::LayerSpec& spec, controller::LayerGenome genome, const char* reference) {
        storage::LayerFile layer;
        layer.spec = spec;
        layer.genome = std::move(genome);
        layer.provenance = {
            {"reference", reference},
            {"source", "hand-built: evolution/reference_controllers.cpp, evolution/reference_layers.cpp"}};
        return layer;
    };
    // L1 is wired as in L1 and L1+L2 (conditional from the external input); in L1+L2+L3 evolve rewires nothing,
    // so the follower files are for the L1 and L1+L2 stages (--base-layers checks the wiring against the stage).
    return {
        {"reference-follower.json", file(l1.layers[0], evolution::followerLayer(), "follower")},
        {"reference-searcher.json", file(l1.layers[0], evolution::searchingFollowerLayer(), "searcher")},
        {"reference-avoidance-reflex.json",
         file(l1l2.layers[1], evolution::avoidanceReflexLayer(), "avoidance reflex")},
        {"reference-skirting.json", file(l1l2.layers[1], evolution::skirtingLayer(), "skirting")},
        {"reference-latch.json", file(full.layers[2], evolution::latchLayer(), "latch")},
    };
}

}  // namespace study
