// sim/world.cpp: the Box2D-backed world of one trial (SPEC sections 4 and 9). Box2D stays in this file.
#include "sim/world.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include <box2d/box2d.h>

#include "common/error.h"
#include "common/rng.h"
#include "geometry.h"
#include "placement.h"

namespace sim {

namespace {

constexpr double kPi = std::numbers::pi;

/// Thickness of the four wall boxes outside the arena, cm: far more than the robot can sink in one step.
constexpr double kWallThickness = 10.0;

/// Friction of the robot and of every obstacle and wall in mode `stop`. Box2D mixes it as
/// sqrt(f1 * f2) = 10, enough to cancel the tangential motion of a robot that hits a surface at up to
/// atan(10) = 84 degrees from its normal inside the time-of-impact sub-step, where our own rule (below)
/// cannot act. Mode `slide` uses 0.
constexpr float kStopFriction = 10.0f;

/// Tolerance between Box2D's float position and our double target, cm, below which a contact-free
/// substep counts as free motion and the exact double target is kept. Float rounding of positions up
/// to 100 cm is below 1e-5 cm; any contact response is orders of magnitude larger.
constexpr double kFreeMotionTolerance = 1e-4;

/// A translation counts as "into" a touching surface when its component along the outward normal is
/// below minus this, cm per substep; so driving exactly along a wall is not stopped by rounding.
constexpr double kIntoSurfaceTolerance = 1e-9;

/// Margin, cm, around the robot's disc within which a static fixture's AABB makes it "near" (a candidate for
/// touching the robot or containing a sensor point on its rim). A touching shape or a fixture containing a rim
/// point has an AABB within the solver's skin (0.01 cm) of the disc; float rounding is ~1e-5 cm and the double
/// pose sits within kFreeMotionTolerance of the body, so 0.5 cm only widens the candidate list, never changes
/// an answer.
constexpr double kNearMargin = 0.5;

/// How far, cm per axis, the robot may move before the list of static fixtures around it is rebuilt: the list
/// holds those within the IR sensors' reach + kNearMargin + this, so until then it contains every fixture that
/// is near the robot or that an IR ray could hit (a few control steps).
constexpr double kAroundReach = 4.0;

/// Margin, cm, around a fixture's AABB for the test that a ray misses it. Box2D reports a polygon hit only
/// where the ray enters the polygon (its core, 0.01 cm inside the AABB), up to float rounding (~1e-5 cm); so
/// a ray that misses the AABB grown by this cannot hit the fixture.
constexpr double kRayMargin = 0.01;

/// Whether the segment from a to b certainly misses `box` grown by kRayMargin (slab test in double).
[[gnu::always_inline]] inline bool segmentMisses(b2Vec2 a, b2Vec2 b, const b2AABB& box)
{
    const double p[2] = {static_cast<double>(a.x), static_cast<double>(a.y)};
    const double d[2] = {static_cast<double>(b.x) - p[0], static_cast<double>(b.y) - p[1]};
    const double lo[2] = {static_cast<double>(box.lowerBound.x) - kRayMargin,
                          static_cast<double>(box.lowerBound.y) - kRayMargin};
    const double hi[2] = {static_cast<double>(box.upperBound.x) + kRayMargin,
                          static_cast<double>(box.upperBound.y) + kRayMargin};
    // The segment's own box first: most misses end here, without a division.
    for (int k = 0; k < 2; ++k) {
        if (std::max(p[k], p[k] + d[k]) < lo[k] || std::min(p[k], p[k] + d[k]) > hi[k]) return true;
    }
    double t0 = 0.0;
    double t1 = 1.0;
    for (int k = 0; k < 2; ++k) {
        if (d[k] == 0.0) continue;  // inside the slab (checked above)
        double ta = (lo[k] - p[k]) / d[k];
        double tb = (hi[k] - p[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    // Touching the grown box counts as a possible hit; a margin on t absorbs the rounding of the divisions.
    return t0 > t1 + 1e-9;
}

using detail::kNoiseStream;
using detail::kRelocationStream;

b2Vec2 toB2(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

/// Counts contacts that begin touching. Every contact involves the robot: it is the only dynamic body,
/// and Box2D makes no contacts between static bodies.
class ContactCounter : public b2ContactListener {
public:
    void BeginContact(b2Contact* /*contact*/) override { ++m_begun; }
    int begun() const { return m_begun; }

private:
    int m_begun = 0;
};

/// Closest-hit ray cast: clipping with `return fraction` leaves the nearest fixture, since Box2D does not
/// report fixtures in order; the robot's own fixture is filtered with -1.
class ClosestHit : public b2RayCastCallback {
public:
    explicit ClosestHit(const b2Fixture* ignore) : m_ignore(ignore) {}

    float ReportFixture(b2Fixture* fixture, const b2Vec2& /*point*/, const b2Vec2& /*normal*/, float fraction) override
    {
        if (fixture == m_ignore) return -1.0f;
        m_hit = true;
        m_fraction = fraction;
        return fraction;
    }

    bool hit() const { return m_hit; }
    float fraction() const { return m_fraction; }

private:
    const b2Fixture* m_ignore;
    bool m_hit = false;
    float m_fraction = 1.0f;
};

/// Finds whether a point lies inside (or on) any fixture but the robot's.
class PointInside : public b2QueryCallback {
public:
    PointInside(const b2Fixture* ignore, b2Vec2 point) : m_ignore(ignore), m_point(point) {}

    bool ReportFixture(b2Fixture* fixture) override
    {
        if (fixture != m_ignore && fixture->TestPoint(m_point)) {
            m_inside = true;
            return false;  // one is enough
        }
        return true;
    }

    bool inside() const { return m_inside; }

private:
    const b2Fixture* m_ignore;
    b2Vec2 m_point;
    bool m_inside = false;
};

/// The pose after moving for `dt` along the differential-drive arc with speed v and turn rate w.
/// Chord form: length v*dt*sinc(w*dt/2) along heading + w*dt/2, which is exact for any w (w = 0 gives a
/// straight line) and has no cancellation for small w.
Pose advanceArc(const Pose& p, double v, double w, double dt)
{
    const double half = 0.5 * w * dt;
    const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
    const double chord = v * dt * sinc;
    const double direction = p.heading + half;
    return {p.x + chord * std::cos(direction), p.y + chord * std::sin(direction),
            detail::wrapAngle(p.heading + w * dt)};
}

}  // namespace

struct World::Impl {
    Impl(const WorldConfig& cfg, std::uint64_t seed, const TrialSetup& trial)
        : config(cfg), setup(trial), relocationRng(common::deriveSeed({seed, kRelocationStream})),
          noiseRng(common::deriveSeed({seed, kNoiseStream})), world(b2Vec2(0.0f, 0.0f))
    {}

    WorldConfig config;
    TrialSetup setup;
    common::Rng relocationRng;
    common::Rng noiseRng;
    b2World world;  // owns every body; destroyed with the Impl
    ContactCounter contacts;
    b2Body* robot = nullptr;
    b2Fixture* robotFixture = nullptr;

    /// A wall or obstacle fixture with its AABB (static bodies never move, so both are constant).
    struct StaticFixture {
        const b2Fixture* fixture = nullptr;
        const b2PolygonShape* shape = nullptr;
        const b2Transform* transform = nullptr;  // its body's
        b2AABB box;
    };
    /// A touching static fixture at the robot's current transform, with the outward surface normal, as
    /// Box2D's contact would report it after a refresh.
    struct Touch {
        const b2Fixture* fixture = nullptr;
        b2Vec2 normal;  // b2WorldManifold normal, from the polygon (fixture A) to the robot (fixture B)
    };
    std::vector<StaticFixture> statics;        // every wall and obstacle fixture, in creation order
    std::vector<const StaticFixture*> around;  // those within IR reach + kNearMargin + kAroundReach of aroundCentre
    b2Vec2 aroundCentre{0.0f, 0.0f};
    bool aroundValid = false;
    std::vector<const StaticFixture*> near;  // those within kNearMargin of the robot (see viewContacts)
    std::vector<Touch> touches;              // those touching the robot
    b2AABB nearBox;                          // the robot's disc grown by kNearMargin
    int unseenBegins = 0;  // BeginContact events Box2D will fire at its next Collide (see viewContacts)

    std::vector<Obstacle> obstacles;
    std::array<Vec2, 2> lights{};
    std::array<Vec2, 2> firstLights{};  // the trial's first pair: a relocation's last resort
    Pose pose;                          // in double; the body holds its float copy
    double distanceToTarget = 0.0;      // from pose to the target light, kept up to date with both

    int steps = 0;
    int rightTouches = 0;
    int wrongTouches = 0;
    int collisions = 0;
    int lightMoves = 0;
    int placementRetries = 0;  // layout redraws plus relocation retries (0 in every run of the spec-v2 world seen)
    int haltRemaining = 0;
    std::array<double, 2> pendingContact{};  // LEARN: flagged by a touch, read by the next sense()
    double pendingFeedback = 0.0;
    Readings readings;  // cached at the end of construction and of every step (noise needs the RNG)

    float friction() const { return config.collisionMode == CollisionMode::Stop ? kStopFriction : 0.0f; }

    void buildBodies();
    void refreshContacts();
    void viewContacts();
    bool pointInsideStatic(b2Vec2 p) const;
    bool rayMayHit(b2Vec2 from, b2Vec2 to, bool local) const;
    void computeReadings();
    double touchReach() const { return config.robotRadius + config.touchMargin; }
};

void World::Impl::buildBodies()
{
    world.SetAllowSleeping(false);  // a resting robot must still see its contacts updated
    world.SetContinuousPhysics(config.continuousPhysics);
    world.SetContactListener(&contacts);

    b2FixtureDef staticFixture;
    staticFixture.friction = friction();
    staticFixture.restitution = 0.0f;

    // Walls: four boxes just outside [0, W] x [0, H], long enough to close the corners.
    {
        b2BodyDef def;  // static by default
        b2Body* walls = world.CreateBody(&def);
        const double w = config.arenaWidth;
        const double h = config.arenaHeight;
        const double t = 0.5 * kWallThickness;
        const struct {
            double cx, cy, hx, hy;
        } boxes[4] = {
            {-t, 0.5 * h, t, 0.5 * h + 2 * t},     // left
            {w + t, 0.5 * h, t, 0.5 * h + 2 * t},  // right
            {0.5 * w, -t, 0.5 * w + 2 * t, t},     // bottom
            {0.5 * w, h + t, 0.5 * w + 2 * t, t},  // top
        };
        for (const auto& b : boxes) {
            b2PolygonShape shape;
            shape.SetAsBox(static_cast<float>(b.hx), static_cast<float>(b.hy), toB2(b.cx, b.cy), 0.0f);
            staticFixture.shape = &shape;
            walls->CreateFixture(&staticFixture);
        }
    }

    for (const Obstacle& o : obstacles) {
        b2BodyDef def;
        b2Body* body = world.CreateBody(&def);
        b2PolygonShape shape;
        shape.SetAsBox(static_cast<float>(o.halfWidth), static_cast<float>(o.halfHeight), toB2(o.centre.x, o.centre.y),
                       static_cast<float>(o.angle));
        staticFixture.shape = &shape;
        body->CreateFixture(&staticFixture);
    }

    b2BodyDef robotDef;
    robotDef.type = b2_dynamicBody;
    robotDef.position = toB2(pose.x, pose.y);
    robotDef.fixedRotation = true;  // we integrate the heading ourselves; contacts never spin the robot
    robotDef.allowSleep = false;
    robot = world.CreateBody(&robotDef);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(config.robotRadius);
    b2FixtureDef robotFixtureDef;
    robotFixtureDef.shape = &circle;
    robotFixtureDef.density = 1.0f;
    robotFixtureDef.friction = friction();
    robotFixtureDef.restitution = 0.0f;
    robotFixture = robot->CreateFixture(&robotFixtureDef);

    for (b2Body* b = world.GetBodyList(); b; b = b->GetNext()) {
        if (b->GetType() != b2_staticBody) continue;
        for (b2Fixture* f = b->GetFixtureList(); f; f = f->GetNext()) {
            assert(f->GetType() == b2Shape::e_polygon);
            statics.push_back(
                {f, static_cast<const b2PolygonShape*>(f->GetShape()), &b->GetTransform(), f->GetAABB(0)});
        }
    }
    around.reserve(statics.size());
    near.reserve(statics.size());
    touches.reserve(statics.size());
}

void World::Impl::refreshContacts()
{
    // A zero-length Step finds new proxy pairs and updates every contact's touching state (firing
    // BeginContact) at the current positions, without solving or moving anything. Used once, at the build;
    // after each substep viewContacts() computes the same answers without it.
    world.Step(0.0f, config.velocityIterations, config.positionIterations);
    viewContacts();
#ifndef NDEBUG
    // Right after a real refresh the computed view must agree with Box2D's contacts.
    assert(unseenBegins == 0);
    std::size_t touching = 0;
    for (const b2ContactEdge* e = robot->GetContactList(); e; e = e->next) touching += e->contact->IsTouching() ? 1 : 0;
    assert(touching == touches.size());
#endif
}

void World::Impl::viewContacts()
{
    // What Box2D's contacts would say after a zero-length Step here, without running one (it cost a sixth of
    // a control step: its FindNewContacts, Collide and four profiling-timer reads). The skipped Step changes
    // nothing Box2D keeps: the next Step(h) starts with the same FindNewContacts (SetTransform flags it) and
    // the same Collide, and a second Collide at unchanged positions is a no-op (same manifolds, impulses
    // copied by id, no touching transitions). So only the answers are needed, and these are computed with
    // Box2D's own functions on the same inputs:
    // - touching: b2PolygonAndCircleContact::Evaluate is b2CollidePolygonAndCircle(polygon A, xfA, circle B,
    //   xfB) with the bodies' transforms; touching means pointCount > 0, and the normal is
    //   b2Contact::GetWorldManifold's. Every touching pair has a contact after a refresh (touching shapes
    //   have overlapping fat AABBs), so testing the near fixtures tests every contact that could touch.
    // - BeginContact: the next Collide fires it for each touching fixture whose contact is absent or not
    //   flagged touching now; those are counted here (unseenBegins) and subtracted when Box2D fires them.
    const b2Vec2 c = robot->GetPosition();
    const float reach = static_cast<float>(config.robotRadius + kNearMargin);
    nearBox.lowerBound = b2Vec2(c.x - reach, c.y - reach);
    nearBox.upperBound = b2Vec2(c.x + reach, c.y + reach);
    if (!aroundValid || std::abs(static_cast<double>(c.x) - static_cast<double>(aroundCentre.x)) > kAroundReach ||
        std::abs(static_cast<double>(c.y) - static_cast<double>(aroundCentre.y)) > kAroundReach) {
        // 0.01 cm beyond the bound absorbs the float rounding of both boxes' corners (~1e-5 cm).
        const float wide = static_cast<float>(config.robotRadius + config.irRange + kNearMargin + kAroundReach + 0.01);
        b2AABB box;
        box.lowerBound = b2Vec2(c.x - wide, c.y - wide);
        box.upperBound = b2Vec2(c.x + wide, c.y + wide);
        around.clear();
        for (const StaticFixture& s : statics) {
            if (b2TestOverlap(s.box, box)) around.push_back(&s);
        }
        aroundCentre = c;
        aroundValid = true;
    }
    near.clear();
    touches.clear();
    unseenBegins = 0;
    const b2Transform& xfRobot = robot->GetTransform();
    const auto* circle = static_cast<const b2CircleShape*>(robotFixture->GetShape());
    for (const StaticFixture* s : around) {
        if (!b2TestOverlap(s->box, nearBox)) continue;
        near.push_back(s);
        b2Manifold manifold;
        b2CollidePolygonAndCircle(&manifold, s->shape, *s->transform, circle, xfRobot);
        if (manifold.pointCount == 0) continue;
        b2WorldManifold worldManifold;
        worldManifold.Initialize(&manifold, *s->transform, s->shape->m_radius, xfRobot, circle->m_radius);
        touches.push_back({s->fixture, worldManifold.normal});
        bool flagged = false;
        for (const b2ContactEdge* e = robot->GetContactList(); e; e = e->next) {
            const b2Contact* contact = e->contact;
            if (contact->GetFixtureA() == s->fixture || contact->GetFixtureB() == s->fixture) {
                flagged = contact->IsTouching();
                break;
            }
        }
        unseenBegins += flagged ? 0 : 1;
    }
}

bool World::Impl::pointInsideStatic(b2Vec2 p) const
{
    // A fixture whose TestPoint(p) is true contains p, so its AABB does; for p in nearBox (every sensor point
    // on the rim is) such a fixture is in `near`, which viewContacts() filled at the current position. This
    // gives the answer of the broad-phase query below, which replaced a tree query per sensor (15% of a
    // control step, measured with callgrind).
    if (nearBox.lowerBound.x <= p.x && p.x <= nearBox.upperBound.x && nearBox.lowerBound.y <= p.y &&
        p.y <= nearBox.upperBound.y) {
        for (const StaticFixture* s : near) {
            // TestPoint is true only inside the polygon, hence inside its AABB: test that first.
            const b2AABB& b = s->box;
            if (b.lowerBound.x <= p.x && p.x <= b.upperBound.x && b.lowerBound.y <= p.y && p.y <= b.upperBound.y &&
                s->fixture->TestPoint(p)) {
                return true;
            }
        }
        return false;
    }
    PointInside query(robotFixture, p);
    b2AABB box;
    box.lowerBound = p - b2Vec2(1e-3f, 1e-3f);
    box.upperBound = p + b2Vec2(1e-3f, 1e-3f);
    world.QueryAABB(&query, box);
    return query.inside();
}

bool World::Impl::rayMayHit(b2Vec2 from, b2Vec2 to, bool local) const
{
    // False only if the segment misses every static fixture's grown AABB, so Box2D's RayCast would report
    // nothing but the robot (which ClosestHit filters): the cast is skipped with the same answer. `local`: the
    // segment lies within the IR reach of the robot, so `around` holds every fixture it could hit.
    if (local) {
        for (const StaticFixture* s : around) {
            if (!segmentMisses(from, to, s->box)) return true;
        }
        return false;
    }
    for (const StaticFixture& s : statics) {
        if (!segmentMisses(from, to, s.box)) return true;
    }
    return false;
}

void World::Impl::computeReadings()
{
    Readings r;
    const double R = config.robotRadius;

    // Obstacle sensors: rays from the rim. Box2D's polygon RayCast does not report a polygon that contains
    // the ray's start (tested in box2d_facts_test.cpp), which happens when the robot is pressed against a
    // surface within the solver's slop; the surface is then at the rim, d = 0, so the reading is 1.
    // cos and sin of each direction are computed once per step: the centre IR ray and the light sensors
    // (offset 0 by default) share the heading, and each light sensor uses its facing twice.
    const double irOffsets[3] = {config.irAngle, 0.0, -config.irAngle};
    std::array<double, 3> irAngle{};
    std::array<double, 3> irCos{};
    std::array<double, 3> irSin{};
    for (std::size_t i = 0; i < 3; ++i) {
        irAngle[i] = pose.heading + irOffsets[i];
        irCos[i] = std::cos(irAngle[i]);
        irSin[i] = std::sin(irAngle[i]);
    }
    for (std::size_t i = 0; i < 3; ++i) {
        const double cx = irCos[i];
        const double sy = irSin[i];
        const b2Vec2 start = toB2(pose.x + R * cx, pose.y + R * sy);
        if (pointInsideStatic(start)) {
            r.ir[i] = 1.0;
            continue;
        }
        const b2Vec2 end = toB2(pose.x + (R + config.irRange) * cx, pose.y + (R + config.irRange) * sy);
        if (!rayMayHit(start, end, true)) {
            r.ir[i] = 0.0;  // nothing within reach: what the cast below would give
            continue;
        }
        ClosestHit hit(robotFixture);
        world.RayCast(&hit, start, end);
        r.ir[i] = hit.hit() ? 1.0 - static_cast<double>(hit.fraction()) : 0.0;
    }

    // Light sensors: on the rim, facing heading +offset (A) and -offset (B); each sees only its own light.
    const double offset = config.lightSensorOffsetDeg * kPi / 180.0;
    for (std::size_t i = 0; i < 2; ++i) {
        const double facing = pose.heading + (i == 0 ? offset : -offset);
        // Reuse the centre ray's values only for the bit-identical argument (+0.0 and -0.0 differ in sin).
        const bool sameAsCentre = std::bit_cast<std::uint64_t>(facing) == std::bit_cast<std::uint64_t>(irAngle[1]);
        const double cf = sameAsCentre ? irCos[1] : std::cos(facing);
        const double sf = sameAsCentre ? irSin[1] : std::sin(facing);
        const Vec2 sensor{pose.x + R * cf, pose.y + R * sf};
        const Vec2 toLight{lights[i].x - sensor.x, lights[i].y - sensor.y};
        const double facingDot = toLight.x * cf + toLight.y * sf;
        if (facingDot <= 0.0 && (toLight.x != 0.0 || toLight.y != 0.0)) {
            // Behind or beside the sensor: cos(theta) <= 0, so s below would be exactly +0 (no ray either).
            r.light[i] = 0.0;
            continue;
        }
        const double d = std::hypot(toLight.x, toLight.y);
        const double cosTheta = d > 0.0 ? facingDot / d : 1.0;
        const double ratio = d / config.lightFalloff;
        double s = std::max(0.0, cosTheta) / (1.0 + ratio * ratio);
        if (s > 0.0 && config.lightOcclusion) {
            const b2Vec2 from = toB2(sensor.x, sensor.y);
            const b2Vec2 to = toB2(lights[i].x, lights[i].y);
            // A sensor inside a surface (pressed against it, within the slop) is covered.
            if (pointInsideStatic(from)) {
                s = 0.0;
            } else if (from != to && rayMayHit(from, to, false)) {
                ClosestHit hit(robotFixture);
                world.RayCast(&hit, from, to);
                if (hit.hit()) s = 0.0;
            }
        }
        r.light[i] = s;
    }

    if (setup.lightMode == LightMode::RelocateOnTouch) {
        r.contact = pendingContact;
        r.feedback = pendingFeedback;
    } else {
        for (std::size_t i = 0; i < 2; ++i) {
            const bool far = detail::certainlyLonger(pose.x - lights[i].x, pose.y - lights[i].y, touchReach());
            r.contact[i] = !far && detail::distance({pose.x, pose.y}, lights[i]) <= touchReach() ? 1.0 : 0.0;
        }
        r.feedback = 0.0;
    }

    // Noise on the measured channels only: contact and feedback are event flags, not measurements.
    if (config.sensorNoise > 0.0) {
        const double n = config.sensorNoise;
        for (double& v : r.ir) v = std::clamp(v + noiseRng.uniform(-n, n), 0.0, 1.0);
        for (double& v : r.light) v = std::clamp(v + noiseRng.uniform(-n, n), 0.0, 1.0);
    }
    readings = r;
}

void checkPlacement(const WorldConfig& config, std::uint64_t seed)
{
    config.validate();
    detail::placeLayout(config, seed, std::nullopt, std::nullopt, std::nullopt);
}

World::World(const WorldConfig& config, std::uint64_t seed, const TrialSetup& setup)
{
    config.validate();
    m_impl = std::make_unique<Impl>(config, seed, setup);
    Impl& w = *m_impl;

    // Draw order from the placement stream: obstacles, then lights (A, B), then the robot (position,
    // heading). A part given in `setup` skips its draws; the later parts are drawn against it.
    // A layout without room is redrawn from a derived seed (detail::placeLayout), counted in placementRetries().
    detail::Layout layout = detail::placeLayout(config, seed, setup.obstacles, setup.lights, setup.robotStart);
    w.obstacles = std::move(layout.obstacles);
    w.lights = layout.lights;
    w.firstLights = layout.lights;
    w.pose = layout.robot;
    w.placementRetries = layout.redraws;
    w.pose.heading = detail::wrapAngle(w.pose.heading);

    w.buildBodies();
    w.refreshContacts();  // contacts touching at the start (hand-made scenes) are not counted as collisions
    w.distanceToTarget = detail::distance({w.pose.x, w.pose.y}, w.lights[static_cast<std::size_t>(setup.target)]);
    w.computeReadings();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

Readings World::sense() const { return m_impl->readings; }

StepEvents World::step(WheelCommand command)
{
    Impl& w = *m_impl;
    const WorldConfig& c = w.config;
    assert(!std::isnan(command.left) && !std::isnan(command.right));

    double left = std::clamp(command.left, -1.0, 1.0);
    double right = std::clamp(command.right, -1.0, 1.0);
    if (c.motorNoise > 0.0) {
        // Clamped again so that the speed never exceeds maxWheelSpeed (Box2D caps translation silently).
        left = std::clamp(left + w.noiseRng.uniform(-c.motorNoise, c.motorNoise), -1.0, 1.0);
        right = std::clamp(right + w.noiseRng.uniform(-c.motorNoise, c.motorNoise), -1.0, 1.0);
    }
    const double vl = left * c.maxWheelSpeed;
    const double vr = right * c.maxWheelSpeed;
    const double v = 0.5 * (vl + vr);
    const double omega = (vr - vl) / c.wheelBase;

    const bool halted = w.haltRemaining > 0;
    if (halted) --w.haltRemaining;

    const int begunBefore = w.contacts.begun();
    const int unseenBefore = w.unseenBegins;
    const double h = c.controlPeriod / c.physicsSubsteps;
    const float hf = static_cast<float>(h);
    for (int k = 0; k < c.physicsSubsteps; ++k) {
        Pose target = advanceArc(w.pose, v, omega, h);
        double dx = target.x - w.pose.x;
        double dy = target.y - w.pose.y;

        // Collision rule on the contact normals (as of the last viewContacts(), at the current position).
        const bool touching = !w.touches.empty();
        bool blocked = halted;
        if (c.collisionMode == CollisionMode::Stop) {
            for (const Impl::Touch& t : w.touches) {
                // The normal points from the surface (fixture A) to the robot (fixture B): out of the surface.
                const double along = dx * t.normal.x + dy * t.normal.y;
                if (along < -kIntoSurfaceTolerance) blocked = true;
            }
        }
        // `stop`: any push into a touching surface cancels the whole translation for this substep, so the
        // robot cannot slide along it; rotation still applies, so it can turn on the spot and leave.
        if (blocked) {
            dx = 0.0;
            dy = 0.0;
            target.x = w.pose.x;
            target.y = w.pose.y;
        }

        w.robot->SetLinearVelocity(b2Vec2(static_cast<float>(dx / h), static_cast<float>(dy / h)));
        w.world.Step(hf, c.velocityIterations, c.positionIterations);

        const b2Vec2 p = w.robot->GetPosition();
        // (hypot only when the squared distance cannot decide: it almost always can.)
        const double ex = static_cast<double>(p.x) - target.x;
        const double ey = static_cast<double>(p.y) - target.y;
        const bool free = !touching &&
            (detail::certainlyShorter(ex, ey, kFreeMotionTolerance) ||
             (!detail::certainlyLonger(ex, ey, kFreeMotionTolerance) && std::hypot(ex, ey) <= kFreeMotionTolerance));
        if (free) {
            // Box2D did not act: keep the exact double pose and put the body on it.
            w.pose = target;
            w.robot->SetTransform(toB2(target.x, target.y), 0.0f);
        } else {
            // The solver (or a time-of-impact event) moved the robot: its position is the truth.
            w.pose = {static_cast<double>(p.x), static_cast<double>(p.y), target.heading};
        }
        w.viewContacts();
    }

    StepEvents events;
    events.collided = !w.touches.empty();
    // Box2D fired last step's unseen BeginContacts in this step's first Collide; this step's are unseen yet.
    const int begun = w.contacts.begun() - begunBefore - unseenBefore + w.unseenBegins;
    events.newCollision = begun > 0;
    w.collisions += begun;
    if (events.newCollision && c.haltSteps > 0) w.haltRemaining = c.haltSteps;

    // Touch: the nearer light within reach counts (A on an exact tie).
    const Vec2 centre{w.pose.x, w.pose.y};
    const double reach = w.touchReach();
    const std::size_t target = static_cast<std::size_t>(w.setup.target);
    const std::size_t other = 1 - target;
    // The target's distance is kept for distanceToTarget(); the other light's is computed only when it might be
    // within reach. Otherwise it is certainly beyond reach, and +inf gives the same decisions below: that light
    // is not touched, and a target within reach wins the comparison.
    w.distanceToTarget = detail::distance(centre, w.lights[target]);
    const bool otherFar = detail::certainlyLonger(centre.x - w.lights[other].x, centre.y - w.lights[other].y, reach);
    const double dOther =
        otherFar ? std::numeric_limits<double>::infinity() : detail::distance(centre, w.lights[other]);
    const double dA = target == 0 ? w.distanceToTarget : dOther;
    const double dB = target == 0 ? dOther : w.distanceToTarget;
    w.pendingContact = {0.0, 0.0};
    w.pendingFeedback = 0.0;
    if (std::min(dA, dB) <= reach) {
        events.touched = true;
        events.touchedLight = dA <= dB ? LightId::A : LightId::B;
        events.correct = events.touchedLight == w.setup.target;
        if (w.setup.lightMode == LightMode::RelocateOnTouch) {
            if (events.correct) {
                ++w.rightTouches;
            } else {
                ++w.wrongTouches;
            }
            w.pendingContact[static_cast<std::size_t>(events.touchedLight)] = 1.0;
            w.pendingFeedback = events.correct ? 1.0 : -1.0;
            const detail::Relocation moved =
                detail::relocateLights(c, w.obstacles, centre, w.firstLights, w.relocationRng);
            w.lights = moved.lights;
            w.placementRetries += moved.retries;
            ++w.lightMoves;
            w.distanceToTarget = detail::distance(centre, w.lights[target]);
        }
    }

    ++w.steps;
    w.computeReadings();
    return events;
}

Pose World::pose() const { return m_impl->pose; }

double World::distanceToTarget() const { return m_impl->distanceToTarget; }

double World::distanceToLight(LightId id) const
{
    return detail::distance({m_impl->pose.x, m_impl->pose.y}, light(id));
}

Vec2 World::light(LightId id) const { return m_impl->lights[static_cast<std::size_t>(id)]; }

const std::vector<Obstacle>& World::obstacles() const { return m_impl->obstacles; }

const TrialSetup& World::setup() const { return m_impl->setup; }

const WorldConfig& World::config() const { return m_impl->config; }

int World::stepCount() const { return m_impl->steps; }

int World::rightTouches() const { return m_impl->rightTouches; }

int World::wrongTouches() const { return m_impl->wrongTouches; }

int World::collisions() const { return m_impl->collisions; }

int World::lightMoves() const { return m_impl->lightMoves; }

int World::placementRetries() const { return m_impl->placementRetries; }

}  // namespace sim
