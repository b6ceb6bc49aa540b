// tests/controller/connection_layer_test.cpp: mutation of connection layers and the neutral drift to 5.
#include "controller/connection_layer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "common/rng.h"

namespace controller {
namespace {

ConnectionLayer layerWith(int n)
{
    ConnectionLayer l{1, 0, {}};
    for (int i = 0; i < n; ++i) l.connections.push_back(Connection{i % 6, i % 5, -1.0 + 0.2 * i});
    return l;
}

TEST(ConnectionMutation, ProbabilityOneDeletesEverythingThenAdds)
{
    ConnectionLayer l = layerWith(7);
    common::Rng rng(1);
    mutateConnections(l, ConnectionEndpoints{6, 5}, ConnectionMutation{1.0, 0.0, 0.4}, rng);
    EXPECT_TRUE(l.connections.empty());
    l = layerWith(7);
    mutateConnections(l, ConnectionEndpoints{6, 5}, ConnectionMutation{1.0, 1.0, 0.4}, rng);
    ASSERT_EQ(l.connections.size(), 1U);  // all 7 deleted, then one added with probability 1
    EXPECT_GE(l.connections[0].source, 0);
    EXPECT_LT(l.connections[0].source, 6);
    EXPECT_GE(l.connections[0].target, 0);
    EXPECT_LT(l.connections[0].target, 5);
    EXPECT_LE(std::fabs(l.connections[0].weight), 2.0);
}

TEST(ConnectionMutation, FollowsTheDocumentedDrawOrder)
{
    // Replay the documented order with a twin generator: delete draws, perturb draws (+ normal), add draw.
    const ConnectionMutation m{0.3, 2.0, 0.4};
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
        ConnectionLayer l = layerWith(10);
        common::Rng rng(seed);
        mutateConnections(l, ConnectionEndpoints{6, 5}, m, rng);

        common::Rng twin(seed);
        std::vector<Connection> expected;
        for (const Connection& c : layerWith(10).connections)
            if (!twin.bernoulli(0.3)) expected.push_back(c);
        for (Connection& c : expected)
            if (twin.bernoulli(0.3)) c.weight = std::clamp(c.weight + twin.normal(0.0, 0.4), -2.0, 2.0);
        if (twin.bernoulli(0.6)) {
            Connection c;
            c.source = static_cast<int>(twin.below(6));
            c.target = static_cast<int>(twin.below(5));
            c.weight = twin.uniform(-2.0, 2.0);
            expected.push_back(c);
        }
        EXPECT_EQ(l.connections, expected) << "seed " << seed;
        EXPECT_EQ(rng.nextU64(), twin.nextU64());
    }
}

TEST(ConnectionMutation, RatesOfDeletePerturbAdd)
{
    // From 20 connections with p = 0.1: per event 2 deletions and 1.8 perturbations on average (4000
    // events: standard errors ~0.02); from empty with addFactor 5: an addition with probability 0.5.
    common::Rng rng(7);
    double deleted = 0;
    double perturbed = 0;
    double added = 0;
    const int events = 4000;
    for (int e = 0; e < events; ++e) {
        ConnectionLayer l = layerWith(20);
        const ConnectionLayer before = l;
        mutateConnections(l, ConnectionEndpoints{6, 5}, ConnectionMutation{0.1, 0.0, 0.4}, rng);
        deleted += static_cast<double>(20 - l.connections.size());
        // Survivors keep their order and end-points (which are unique in `before`).
        std::size_t j = 0;
        for (const Connection& c : before.connections) {
            if (j < l.connections.size() && l.connections[j].source == c.source &&
                l.connections[j].target == c.target) {
                if (l.connections[j].weight != c.weight) perturbed += 1;
                ++j;
            }
        }
        ASSERT_EQ(j, l.connections.size());
        ConnectionLayer empty{1, 0, {}};
        mutateConnections(empty, ConnectionEndpoints{6, 5}, ConnectionMutation{0.1, 5.0, 0.4}, rng);
        added += static_cast<double>(empty.connections.size());
    }
    EXPECT_NEAR(deleted / events, 2.0, 0.1);
    EXPECT_NEAR(perturbed / events, 1.8, 0.1);
    EXPECT_NEAR(added / events, 0.5, 0.04);
}

TEST(ConnectionMutation, PerturbedWeightsAreClamped)
{
    ConnectionLayer l{1, 0, {Connection{0, 0, 1.99}, Connection{1, 1, -1.99}}};
    common::Rng rng(3);
    const ConnectionMutation m{0.2, 0.0, 50.0};  // huge steps
    for (int e = 0; e < 200; ++e) {
        mutateConnections(l, ConnectionEndpoints{6, 5}, m, rng);
        for (const Connection& c : l.connections) ASSERT_LE(std::fabs(c.weight), 2.0);
    }
}

TEST(ConnectionMutation, NoAdditionWithoutEndpoints)
{
    ConnectionLayer l{1, 0, {}};
    common::Rng rng(3);
    mutateConnections(l, ConnectionEndpoints{6, 0}, ConnectionMutation{1.0, 1.0, 0.4}, rng);
    EXPECT_TRUE(l.connections.empty());
}

TEST(ConnectionMutation, ValidateRejectsAddProbabilityAboveOne)
{
    EXPECT_NO_THROW((ConnectionMutation{0.2, 5.0, 0.4}.validate()));
    EXPECT_THROW((ConnectionMutation{0.3, 5.0, 0.4}.validate()), common::Error);  // 5 * 0.3 = 1.5
    EXPECT_THROW((ConnectionMutation{-0.1, 5.0, 0.4}.validate()), common::Error);
    EXPECT_THROW((ConnectionMutation{0.05, 5.0, -1.0}.validate()), common::Error);
    ConnectionLayer l;
    common::Rng rng(1);
    EXPECT_THROW(mutateConnections(l, ConnectionEndpoints{1, 1}, ConnectionMutation{0.3, 5.0, 0.4}, rng),
                 common::Error);
}

TEST(ConnectionMutation, NeutralExpectedSizeFormula)
{
    const ConnectionMutation m{0.01, 5.0, 0.4};
    EXPECT_DOUBLE_EQ(neutralExpectedSize(0.0, 0, m), 0.0);
    // 5 (1 - 0.99^100) = 5 (1 - 0.36603234) = 3.1698383: the SPEC's "about the paper's 3"
    EXPECT_NEAR(neutralExpectedSize(0.0, 100, m), 3.1698383, 1e-6);
    EXPECT_NEAR(neutralExpectedSize(12.0, 1, m), 0.99 * 12.0 + 0.05, 1e-12);
    EXPECT_NEAR(neutralExpectedSize(0.0, 100000, m), 5.0, 1e-9);
    // From empty it is SPEC section 6's addFactor (1 - (1 - p)^k) to the bit (the report prints it in full).
    for (const int k : {0, 1, 10, 25, 50, 99})
        EXPECT_EQ(neutralExpectedSize(0.0, k, ConnectionMutation{0.05, 5.0, 0.4}), 5.0 * (1.0 - std::pow(0.95, k)));
}

TEST(ConnectionMutation, NeutralSizeDriftsToFive)
{
    // 2000 independent lineages x 300 events, p = 0.05, from empty. The stationary size is about
    // Poisson(5) (variance ~5), so the standard error of the mean over 2000 lineages is ~0.05: the
    // tolerance 0.15 is three standard errors. At k events the same 3-SE rule (variance <= 5) gives 0.15.
    const ConnectionMutation m{0.05, 5.0, 0.4};
    const int lineages = 2000;
    const std::vector<int> checkpoints{5, 10, 20, 50, 100, 300};
    std::vector<double> sum(checkpoints.size(), 0.0);
    double sumSq = 0.0;
    for (int lin = 0; lin < lineages; ++lin) {
        common::Rng rng(common::deriveSeed({2024, static_cast<std::uint64_t>(lin)}));
        ConnectionLayer l{2, 1, {}};
        std::size_t next = 0;
        for (int k = 1; k <= 300; ++k) {
            mutateConnections(l, ConnectionEndpoints{6, 3}, m, rng);
            if (k == checkpoints[next]) {
                sum[next] += static_cast<double>(l.connections.size());
                ++next;
            }
        }
        sumSq += static_cast<double>(l.connections.size() * l.connections.size());
    }
    for (std::size_t i = 0; i < checkpoints.size(); ++i) {
        const double mean = sum[i] / lineages;
        EXPECT_NEAR(mean, neutralExpectedSize(0.0, checkpoints[i], m), 0.15) << "after " << checkpoints[i];
    }
    const double finalMean = sum.back() / lineages;
    EXPECT_NEAR(finalMean, 5.0, 0.15);
    const double variance = sumSq / lineages - finalMean * finalMean;
    EXPECT_NEAR(variance, 5.0, 1.0);
}

}  // namespace
}  // namespace controller
