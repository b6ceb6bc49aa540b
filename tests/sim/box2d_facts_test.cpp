// tests/sim/box2d_facts_test.cpp: the Box2D 2.4.1 behaviour the world is built on, checked directly.
#include <box2d/box2d.h>

#include <gtest/gtest.h>

namespace {

TEST(Box2dFacts, UnitsAndTranslationCap)
{
    EXPECT_EQ(b2_lengthUnitsPerMeter, 1.0f);  // so 1 unit = 1 cm, as SPEC section 9 assumes
    EXPECT_EQ(b2_maxTranslation, 2.0f);       // = maxWheelSpeed * controlPeriod: validate() guards it
    EXPECT_FLOAT_EQ(b2_polygonRadius, 0.01f);
}

TEST(Box2dFacts, PolygonRayCastIgnoresAShapeContainingTheStart)
{
    b2PolygonShape box;
    box.SetAsBox(2.0f, 2.0f);  // [-2, 2]^2
    b2RayCastOutput out;
    b2RayCastInput in;
    in.maxFraction = 1.0f;
    // From outside, a hit at x = -2.
    in.p1.Set(-5.0f, 0.0f);
    in.p2.Set(5.0f, 0.0f);
    ASSERT_TRUE(box.RayCast(&out, in, b2Transform(b2Vec2_zero, b2Rot(0.0f)), 0));
    EXPECT_FLOAT_EQ(out.fraction, 0.3f);
    // From inside (or exactly on the face), no hit at all: the world handles that case itself.
    in.p1.Set(-1.99f, 0.0f);
    EXPECT_FALSE(box.RayCast(&out, in, b2Transform(b2Vec2_zero, b2Rot(0.0f)), 0));
    in.p1.Set(-2.0f, 0.0f);
    EXPECT_FALSE(box.RayCast(&out, in, b2Transform(b2Vec2_zero, b2Rot(0.0f)), 0));
    // TestPoint does see the start, on or inside the face.
    EXPECT_TRUE(box.TestPoint(b2Transform(b2Vec2_zero, b2Rot(0.0f)), b2Vec2(-2.0f, 0.0f)));
}

TEST(Box2dFacts, ZeroStepUpdatesContactsWithoutMoving)
{
    b2World world(b2Vec2(0.0f, 0.0f));
    b2BodyDef wallDef;
    b2Body* wall = world.CreateBody(&wallDef);
    b2PolygonShape box;
    box.SetAsBox(1.0f, 10.0f);
    wall->CreateFixture(&box, 0.0f);
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(10.0f, 0.0f);
    b2Body* ball = world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = 1.0f;
    ball->CreateFixture(&circle, 1.0f);
    world.Step(0.0f, 8, 3);
    EXPECT_EQ(world.GetContactCount(), 0);
    ball->SetTransform(b2Vec2(2.0f, 0.0f), 0.0f);  // rim exactly on the box's face
    world.Step(0.0f, 8, 3);
    ASSERT_EQ(world.GetContactCount(), 1);
    EXPECT_TRUE(world.GetContactList()->IsTouching());
    EXPECT_EQ(ball->GetPosition().x, 2.0f);
}

}  // namespace
