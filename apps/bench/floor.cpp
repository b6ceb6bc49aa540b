// apps/bench/floor.cpp: the bare Box2D loop the project's control step is measured against.
#include "floor.h"

#include <box2d/box2d.h>

#include <cmath>

namespace bench {

namespace {

/// Closest hit, filtering the robot's own fixture (the standard Box2D idiom).
class ClosestRay : public b2RayCastCallback {
public:
    explicit ClosestRay(const b2Fixture* ignore) : m_ignore(ignore) {}
    float ReportFixture(b2Fixture* fixture, const b2Vec2& /*point*/, const b2Vec2& /*normal*/, float fraction) override
    {
        if (fixture == m_ignore) return -1.0f;
        m_fraction = fraction;
        return fraction;
    }
    float fraction() const { return m_fraction; }

private:
    const b2Fixture* m_ignore;
    float m_fraction = 1.0f;
};

b2Vec2 v2(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

}  // namespace

FloorStats runFloor(const std::vector<FloorTrial>& trials, const FloorSettings& s)
{
    FloorStats stats;
    const double t = 5.0;  // half the wall thickness, as sim
    const double a = s.arena;
    const float dt = static_cast<float>(s.controlPeriod / s.physicsSubsteps);
    for (const FloorTrial& trial : trials) {
        b2World world(b2Vec2(0.0f, 0.0f));
        world.SetAllowSleeping(false);
        world.SetContinuousPhysics(s.continuousPhysics);

        b2FixtureDef fixture;
        fixture.friction = s.friction;
        fixture.restitution = 0.0f;
        b2BodyDef staticDef;
        b2Body* walls = world.CreateBody(&staticDef);
        const double boxes[4][4] = {{-t, 0.5 * a, t, 0.5 * a + 2 * t},
                                    {a + t, 0.5 * a, t, 0.5 * a + 2 * t},
                                    {0.5 * a, -t, 0.5 * a + 2 * t, t},
                                    {0.5 * a, a + t, 0.5 * a + 2 * t, t}};
        for (const auto& b : boxes) {
            b2PolygonShape shape;
            shape.SetAsBox(static_cast<float>(b[2]), static_cast<float>(b[3]), v2(b[0], b[1]), 0.0f);
            fixture.shape = &shape;
            walls->CreateFixture(&fixture);
        }
        for (const FloorBox& o : trial.obstacles) {
            b2Body* body = world.CreateBody(&staticDef);
            b2PolygonShape shape;
            shape.SetAsBox(static_cast<float>(o.hx), static_cast<float>(o.hy), v2(o.cx, o.cy),
                           static_cast<float>(o.angle));
            fixture.shape = &shape;
            body->CreateFixture(&fixture);
        }
        b2BodyDef robotDef;
        robotDef.type = b2_dynamicBody;
        robotDef.position = v2(trial.x, trial.y);
        robotDef.fixedRotation = true;
        robotDef.allowSleep = false;
        b2Body* robot = world.CreateBody(&robotDef);
        b2CircleShape circle;
        circle.m_radius = static_cast<float>(s.robotRadius);
        b2FixtureDef robotFixtureDef;
        robotFixtureDef.shape = &circle;
        robotFixtureDef.density = 1.0f;
        robotFixtureDef.friction = s.friction;
        robotFixtureDef.restitution = 0.0f;
        const b2Fixture* robotFixture = robot->CreateFixture(&robotFixtureDef);

        double heading = trial.heading;
        const double r = s.robotRadius;
        for (const auto& command : trial.commands) {
            // Differential drive, integrated simply: the floor needs the same kind of motion, not sim's arc.
            const double vl = command[0] * s.maxWheelSpeed;
            const double vr = command[1] * s.maxWheelSpeed;
            const double v = 0.5 * (vl + vr);
            heading += (vr - vl) / s.wheelBase * s.controlPeriod;
            robot->SetLinearVelocity(v2(v * std::cos(heading), v * std::sin(heading)));
            for (int k = 0; k < s.physicsSubsteps; ++k) world.Step(dt, s.velocityIterations, s.positionIterations);

            const b2Vec2 p = robot->GetPosition();
            const double px = static_cast<double>(p.x);
            const double py = static_cast<double>(p.y);
            const double offsets[3] = {s.irAngle, 0.0, -s.irAngle};
            for (double off : offsets) {
                const double c = std::cos(heading + off);
                const double sn = std::sin(heading + off);
                ClosestRay ray(robotFixture);
                world.RayCast(&ray, v2(px + r * c, py + r * sn),
                              v2(px + (r + s.irRange) * c, py + (r + s.irRange) * sn));
                stats.checksum += static_cast<double>(ray.fraction());
            }
            const double c = std::cos(heading);
            const double sn = std::sin(heading);
            for (int i = 0; i < 2 && s.lightRays; ++i) {
                const double lx = trial.lights[static_cast<std::size_t>(2 * i)];
                const double ly = trial.lights[static_cast<std::size_t>(2 * i + 1)];
                const double sx = px + r * c;
                const double sy = py + r * sn;
                if ((lx - sx) * c + (ly - sy) * sn <= 0.0) continue;  // behind the sensor: no ray, as sim
                ClosestRay ray(robotFixture);
                world.RayCast(&ray, v2(sx, sy), v2(lx, ly));
                stats.checksum += static_cast<double>(ray.fraction());
            }
            bool touching = false;
            for (b2ContactEdge* e = robot->GetContactList(); e; e = e->next)
                touching = touching || e->contact->IsTouching();
            stats.contactSteps += touching ? 1 : 0;
            ++stats.steps;
        }
    }
    return stats;
}

}  // namespace bench
