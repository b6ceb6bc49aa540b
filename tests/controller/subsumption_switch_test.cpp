// tests/controller/subsumption_switch_test.cpp: the pure switch: threshold, priority order, the default driver.
#include "controller/subsumption_switch.h"

#include <gtest/gtest.h>

#include "controller/layered_controller.h"
#include "controller/paper_layouts.h"

namespace controller {
namespace {

TEST(Switch, ThresholdViaSelectDrivingLayer)
{
    const ControllerLayout layout = l1l2Layout();
    const double l1[2] = {0.1, 0.2};
    double l2[3] = {0.3, 0.4, 0.49};
    EXPECT_EQ(selectDrivingLayer(layout.subsumptions, layout.motorLayer, {l1, l2}), 0);
    l2[2] = 0.51;
    EXPECT_EQ(selectDrivingLayer(layout.subsumptions, layout.motorLayer, {l1, l2}), 1);
    l2[2] = 0.5;  // strictly greater than 0.5
    EXPECT_EQ(selectDrivingLayer(layout.subsumptions, layout.motorLayer, {l1, l2}), 0);
}

TEST(Switch, FirstFiringSubsumptionWins)
{
    const std::vector<Subsumption> subsumptions = {Subsumption{2, 2, 0.0}, Subsumption{1, 2, 0.5}};
    const double l1[2] = {0, 0};
    const double l2[3] = {0, 0, 0.9};
    double l3[3] = {0, 0, 0.1};
    EXPECT_EQ(selectDrivingLayer(subsumptions, 0, {l1, l2, l3}), 2);
    l3[2] = -0.1;
    EXPECT_EQ(selectDrivingLayer(subsumptions, 0, {l1, l2, l3}), 1);
}

TEST(Switch, NoSubsumptionFiringLeavesTheMotorLayerDriving)
{
    const std::vector<Subsumption> subsumptions = {Subsumption{1, 2, 0.5}};
    const double l1[2] = {0, 0};
    const double l2[3] = {0, 0, -1.0};
    EXPECT_EQ(selectDrivingLayer(subsumptions, 0, {l1, l2}), 0);
    EXPECT_EQ(selectDrivingLayer(subsumptions, 1, {l1, l2}), 1);  // another default driver
    EXPECT_EQ(selectDrivingLayer({}, 1, {l1, l2}), 1);
}

}  // namespace
}  // namespace controller
