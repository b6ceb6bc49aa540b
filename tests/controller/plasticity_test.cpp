// tests/controller/plasticity_test.cpp: the four Floreano-Mondada rules against hand-computed values.
#include "controller/plasticity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/rng.h"

namespace controller {
namespace {

constexpr double kTol = 1e-12;

TEST(Plasticity, HebbMatchesHandComputation)
{
    // (1 - w) x y = (1 - 0.25) * 0.5 * 0.8 = 0.75 * 0.4 = 0.3
    EXPECT_NEAR(plasticDelta(PlasticRule::Hebb, 0.25, 0.5, 0.8), 0.3, kTol);
}

TEST(Plasticity, PostsynapticMatchesHandComputation)
{
    // w (-1 + x) y + (1 - w) x y = 0.25 * (-0.5) * 0.8 + 0.3 = -0.1 + 0.3 = 0.2
    EXPECT_NEAR(plasticDelta(PlasticRule::Postsynaptic, 0.25, 0.5, 0.8), 0.2, kTol);
}

TEST(Plasticity, PresynapticMatchesHandComputation)
{
    // w x (-1 + y) + (1 - w) x y = 0.25 * 0.5 * (-0.2) + 0.3 = -0.025 + 0.3 = 0.275
    // (MyIcub drops the x in the depression term, which would give -0.05 + 0.3 = 0.25.)
    EXPECT_NEAR(plasticDelta(PlasticRule::Presynaptic, 0.25, 0.5, 0.8), 0.275, kTol);
}

TEST(Plasticity, CovarianceTermValues)
{
    // F(0.5, 0.5) = tanh(4 * 1 - 2) = tanh(2) = 0.96402758007581...
    EXPECT_NEAR(covarianceTerm(0.5, 0.5), 0.9640275800758169, kTol);
    // F(0, 1) = tanh(4 * 0 - 2) = -tanh(2)
    EXPECT_NEAR(covarianceTerm(0.0, 1.0), -0.9640275800758169, kTol);
    // F(0.2, 0.6) = tanh(4 * 0.6 - 2) = tanh(0.4) = 0.37994896225522...
    EXPECT_NEAR(covarianceTerm(0.2, 0.6), 0.379948962255225, kTol);
    // |x - y| = 0.5 exactly: F = tanh(0) = 0
    EXPECT_NEAR(covarianceTerm(0.25, 0.75), 0.0, kTol);
}

TEST(Plasticity, CovarianceSignTrap)
{
    // The cited codes' tanh(4 (1 - |x - y| - 2)) is tanh(-4) = -0.9993 for equal activities; ours is
    // positive exactly when |x - y| < 0.5.
    EXPECT_GT(covarianceTerm(0.3, 0.3), 0.96);
    EXPECT_GT(covarianceTerm(1.0, 0.51), 0.0);
    EXPECT_LT(covarianceTerm(1.0, 0.49), 0.0);
    EXPECT_GT(covarianceTerm(-0.2, 0.2), 0.0);
    EXPECT_LT(covarianceTerm(-0.5, 0.5), 0.0);
}

TEST(Plasticity, CovarianceDeltaBranches)
{
    // F > 0: (1 - w) F = 0.75 * tanh(0.4) = 0.284961721691419
    EXPECT_NEAR(plasticDelta(PlasticRule::Covariance, 0.25, 0.2, 0.6), 0.75 * std::tanh(0.4), kTol);
    // F < 0: w F = 0.25 * (-tanh(2)) = -0.241006895018954
    EXPECT_NEAR(plasticDelta(PlasticRule::Covariance, 0.25, 0.0, 1.0), -0.25 * std::tanh(2.0), kTol);
}

TEST(Plasticity, UpdateScalesByRateAndClamps)
{
    // 0.25 + 0.7 * 0.3 = 0.46
    EXPECT_NEAR(plasticUpdate(PlasticRule::Hebb, 0.7, 0.25, 0.5, 0.8), 0.46, kTol);
    // Raw activities can push past the bounds: post with x = -1, y = 1, w = 1: Δ = 1 * (-2) * 1 = -2 -> clamp 0
    EXPECT_EQ(plasticUpdate(PlasticRule::Postsynaptic, 1.0, 1.0, -1.0, 1.0), 0.0);
    // Hebb with x = y = -1 (raw): Δ = (1 - 0.5) * 1 = 0.5; w = 0.5 + 1.0 * 0.5 = 1.0 (upper bound)
    EXPECT_EQ(plasticUpdate(PlasticRule::Hebb, 1.0, 0.5, -1.0, -1.0), 1.0);
    // Rate 0 changes nothing.
    EXPECT_EQ(plasticUpdate(PlasticRule::Covariance, 0.0, 0.37, 0.9, 0.1), 0.37);
}

TEST(Plasticity, RawSilenceChangesNothingForHebbAndPre)
{
    // With x = 0 (a silent source) Hebb and presynaptic give Δ = 0: a memory is held.
    EXPECT_EQ(plasticDelta(PlasticRule::Hebb, 0.6, 0.0, 0.9), 0.0);
    EXPECT_EQ(plasticDelta(PlasticRule::Presynaptic, 0.6, 0.0, -0.9), 0.0);
}

TEST(Plasticity, WeightsStayInUnitIntervalOverAMillionRandomUpdates)
{
    common::Rng rng(20240601);
    double w[4] = {0.05, 0.05, 0.05, 0.05};  // one running weight per rule
    double lo = 1.0;
    double hi = 0.0;
    for (int i = 0; i < 1000000; ++i) {
        const auto r = static_cast<int>(rng.below(4));
        // Any rate: the genome's four values half of the time, any value in [0, 1] otherwise.
        const double rate = rng.bernoulli(0.5) ? kLearningRates[rng.below(4)] : rng.uniform();
        const double x = rng.uniform(-1.0, 1.0);
        const double y = rng.uniform(-1.0, 1.0);
        w[r] = plasticUpdate(static_cast<PlasticRule>(r), rate, w[r], x, y);
        ASSERT_GE(w[r], 0.0);
        ASSERT_LE(w[r], 1.0);
        lo = std::min(lo, w[r]);
        hi = std::max(hi, w[r]);
    }
    // The walk really visits both ends, so the bounds were exercised.
    EXPECT_EQ(lo, 0.0);
    EXPECT_EQ(hi, 1.0);
}

TEST(Plasticity, ConventionNamesRoundTrip)
{
    EXPECT_EQ(parseActivityConvention("raw"), ActivityConvention::Raw);
    EXPECT_EQ(parseActivityConvention("mapped"), ActivityConvention::Mapped);
    EXPECT_STREQ(toString(ActivityConvention::Mapped), "mapped");
    EXPECT_STREQ(toString(ActivityConvention::Raw), "raw");
    EXPECT_THROW(parseActivityConvention("sigmoid"), common::Error);
}

TEST(PlasticityConfig, ValidateNamesTheField)
{
    PlasticityConfig ok;
    EXPECT_NO_THROW(ok.validate());
    PlasticityConfig scale;
    scale.weightScale = 0.0;
    try {
        scale.validate();
        FAIL() << "no throw";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("weightScale"), std::string::npos) << e.what();
    }
    PlasticityConfig init;
    init.initialWeightMax = 1.5;
    try {
        init.validate();
        FAIL() << "no throw";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("initialWeightMax"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace controller
