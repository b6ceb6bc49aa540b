// tests/controller/genome_test.cpp: gene counts, validation messages, names.
#include "controller/genome.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"

namespace controller {
namespace {

LayerGenome genomeOf(const LayerShape& shape)
{
    LayerGenome g;
    g.shape = shape;
    g.synapses.resize(static_cast<std::size_t>(synapseCount(shape)));
    return g;
}

std::string errorOf(const LayerGenome& g)
{
    try {
        validateGenome(g);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(Genome, SynapseCountsOfThePaperShapes)
{
    EXPECT_EQ(synapseCount(LayerShape{8, 6, 2, SynapseKind::Hybrid, true}), 66);  // 9*6 + 6*2
    EXPECT_EQ(synapseCount(LayerShape{3, 3, 2, SynapseKind::Fixed, true}), 18);   // 4*3 + 3*2
    EXPECT_EQ(synapseCount(LayerShape{3, 0, 3, SynapseKind::Fixed, true}), 12);   // 4*3
    EXPECT_EQ(synapseCount(LayerShape{3, 2, 1, SynapseKind::Hybrid, true}), 10);  // 4*2 + 2*1
    EXPECT_EQ(synapseCount(LayerShape{3, 0, 3, SynapseKind::Fixed, false}), 9);   // l2_bias = false: 3*3
    EXPECT_EQ(synapseCount(LayerShape{3, 2, 3, SynapseKind::Fixed, true}), 14);   // l2_hidden = 2: 4*2 + 2*3
}

TEST(Genome, ValidateShapeRejectsBadSizes)
{
    EXPECT_THROW(validateShape(LayerShape{-1, 2, 1}), common::Error);
    EXPECT_THROW(validateShape(LayerShape{3, 2, 0}), common::Error);
    EXPECT_THROW(validateShape(LayerShape{3, 65, 1}), common::Error);
    EXPECT_THROW(validateShape(LayerShape{64, 2, 1, SynapseKind::Fixed, true}), common::Error);  // 65 with bias
    EXPECT_THROW(validateShape(LayerShape{0, 2, 1, SynapseKind::Fixed, false}), common::Error);  // no input at all
    EXPECT_NO_THROW(validateShape(LayerShape{0, 2, 1, SynapseKind::Fixed, true}));
    try {
        validateShape(LayerShape{3, -2, 1});
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("hidden"), std::string::npos) << e.what();
    }
}

TEST(Genome, WrongGeneCountSaysExpectedAndGot)
{
    LayerGenome g = genomeOf(LayerShape{3, 3, 2});
    g.synapses.pop_back();
    EXPECT_NE(errorOf(g).find("expected 18, got 17"), std::string::npos) << errorOf(g);
    g.synapses.resize(19);
    EXPECT_NE(errorOf(g).find("expected 18, got 19"), std::string::npos) << errorOf(g);
}

TEST(Genome, GeneRangeErrorsNameSynapseAndField)
{
    const LayerGenome base = genomeOf(LayerShape{3, 3, 2, SynapseKind::Hybrid});
    EXPECT_EQ(errorOf(base), "");

    LayerGenome g = base;
    g.synapses[3].weight = 2.5;
    EXPECT_NE(errorOf(g).find("synapse 3: weight"), std::string::npos) << errorOf(g);
    g = base;
    g.synapses[4].weight = std::nan("");
    EXPECT_NE(errorOf(g).find("synapse 4: weight"), std::string::npos) << errorOf(g);
    g = base;
    g.synapses[5].sign = 0;
    EXPECT_NE(errorOf(g).find("synapse 5: sign"), std::string::npos) << errorOf(g);
    g = base;
    g.synapses[6].rateIndex = 4;
    EXPECT_NE(errorOf(g).find("synapse 6: rateIndex"), std::string::npos) << errorOf(g);
    g = base;
    g.synapses[7].rule = static_cast<PlasticRule>(7);
    EXPECT_NE(errorOf(g).find("synapse 7: rule"), std::string::npos) << errorOf(g);

    LayerGenome fixedNet = genomeOf(LayerShape{3, 3, 2, SynapseKind::Fixed});
    fixedNet.synapses[2].plastic = true;
    EXPECT_NE(errorOf(fixedNet).find("synapse 2: type is plastic in a fixed net"), std::string::npos);
    LayerGenome plasticNet = genomeOf(LayerShape{3, 3, 2, SynapseKind::Plastic});
    for (SynapseGene& s : plasticNet.synapses) s.plastic = true;
    EXPECT_EQ(errorOf(plasticNet), "");
    plasticNet.synapses[9].plastic = false;
    EXPECT_NE(errorOf(plasticNet).find("synapse 9: type is fixed in a plastic net"), std::string::npos);
}

TEST(Genome, CopyIsEqualAndStillValid)
{
    LayerGenome g = genomeOf(LayerShape{3, 2, 1, SynapseKind::Hybrid});
    for (std::size_t i = 0; i < g.synapses.size(); ++i) {
        g.synapses[i].weight = -1.9 + 0.37 * static_cast<double>(i);
        g.synapses[i].plastic = i % 3 == 0;
        g.synapses[i].rule = static_cast<PlasticRule>(i % 4);
        g.synapses[i].rateIndex = static_cast<std::uint8_t>((i + 1) % 4);
        g.synapses[i].sign = i % 2 == 0 ? 1 : -1;
    }
    const LayerGenome copy = g;
    EXPECT_EQ(copy, g);
    EXPECT_NO_THROW(validateGenome(copy));
    LayerGenome changed = g;
    changed.synapses[4].sign = static_cast<std::int8_t>(-changed.synapses[4].sign);
    EXPECT_NE(changed, g);
}

TEST(Genome, KindAndRuleNamesRoundTrip)
{
    for (SynapseKind k : {SynapseKind::Fixed, SynapseKind::Plastic, SynapseKind::Hybrid}) {
        EXPECT_EQ(parseSynapseKind(toString(k)), k);
    }
    for (int r = 0; r < 4; ++r) {
        const auto rule = static_cast<PlasticRule>(r);
        EXPECT_EQ(parsePlasticRule(toString(rule)), rule);
    }
    EXPECT_STREQ(toString(SynapseKind::Hybrid), "hybrid");
    EXPECT_STREQ(toString(PlasticRule::Covariance), "cov");
    EXPECT_STREQ(toString(PlasticRule::Postsynaptic), "post");
    EXPECT_THROW(parseSynapseKind("Fixed"), common::Error);
    EXPECT_THROW(parsePlasticRule("oja"), common::Error);
}

}  // namespace
}  // namespace controller
