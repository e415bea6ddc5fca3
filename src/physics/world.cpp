// The only file in vipro that includes Box2D.
#include "vipro/physics/world.hpp"

#include <box2d/box2d.h>
#include <numbers>

#include <algorithm>
#include <cmath>

#include "vipro/core/counter_rng.hpp"

namespace vipro::physics {

namespace {

float f(double v) { return static_cast<float>(v); }

// wheels: left at +b/2 across the chassis (body +y), right at -b/2
constexpr int left_wheel = 0, right_wheel = 1;

}  // namespace

struct World::Impl final : b2ContactListener {
  PhysicsDef physics;
  RobotsDef def;
  Arena arena;
  b2World world{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> bodies;
  std::vector<RobotSample> samples;
  std::vector<double> set_speed;  // rate-limited wheel set speeds, m/s        (robots x 2)
  WorldStats stats;
  double dt = 0.0;
  std::int64_t substeps_done = 0;
  std::int64_t periods_done = 0;
  std::vector<Vec2> drift;  // odometry drift per robot, m
  std::vector<Pose> sensor_error;  // measured minus true pose at the last measurement    (robots)
  std::unique_ptr<Controller> controller;

  // fixtures carry 1 + robot index; walls carry 0
  void BeginContact(b2Contact* contact) override {
    const uintptr_t a = contact->GetFixtureA()->GetUserData().pointer;
    const uintptr_t b = contact->GetFixtureB()->GetUserData().pointer;
    if (a != 0 && b != 0)
      ++stats.robot_contacts;
    else if (a != 0 || b != 0)
      ++stats.wall_contacts;
  }

  void sample(std::size_t i) {
    const b2Body* body = bodies[i];
    const b2Vec2 p = body->GetPosition();
    const b2Vec2 v = body->GetLinearVelocity();
    const b2Vec2 fwd = body->GetWorldVector(b2Vec2(1.0f, 0.0f));
    const b2Vec2 side = body->GetWorldVector(b2Vec2(0.0f, 1.0f));
    RobotSample& s = samples[i];
    s.pose = {p.x, p.y, wrap_angle(body->GetAngle())};
    s.v = b2Dot(v, fwd);
    s.lateral = b2Dot(v, side);
    s.omega = body->GetAngularVelocity();
  }

  // what robot i's sensors say after `periods_done` periods: the true pose, the drift's random walk
  // (one step of σ √period per period), and white noise
  void measure(std::size_t i) {
    const SensingDef& n = physics.sensing;
    RobotSample& s = samples[i];
    s.measured = s.pose;
    if (!n.any()) return;
    const auto step = static_cast<std::uint64_t>(periods_done);
    if (n.odometry_drift > 0.0 && periods_done > 0) {
      const double walk = n.odometry_drift * std::sqrt(physics.period);
      drift[i].x += walk * core::counter_normal(n.seed, 2 * i, step, core::Stream::odometry);
      drift[i].y += walk * core::counter_normal(n.seed, 2 * i + 1, step, core::Stream::odometry);
    }
    s.measured.x += drift[i].x + n.position_noise * core::counter_normal(n.seed, 3 * i, step, core::Stream::sensing);
    s.measured.y += drift[i].y + n.position_noise * core::counter_normal(n.seed, 3 * i + 1, step, core::Stream::sensing);
    s.measured.theta =
        wrap_angle(s.measured.theta + n.heading_noise * core::counter_normal(n.seed, 3 * i + 2, step, core::Stream::sensing));
    sensor_error[i] = {s.measured.x - s.pose.x, s.measured.y - s.pose.y, wrap_angle(s.measured.theta - s.pose.theta)};
  }

  // where robot i's controller believes it is during a period: its true pose moved by the error of
  // the period's measurement (the controller cannot see its true pose)
  Pose believed(std::size_t i) const {
    const Pose& p = samples[i].pose;
    if (!physics.sensing.any()) return p;
    const Pose& e = sensor_error[i];
    return {p.x + e.x, p.y + e.y, wrap_angle(p.theta + e.theta)};
  }

  // the deepest any robot overlaps a wall or an obstacle after this Box2D step
  void measure_penetration() {
    for (b2Contact* c = world.GetContactList(); c != nullptr; c = c->GetNext()) {
      const bool a_robot = c->GetFixtureA()->GetUserData().pointer != 0;
      const bool b_robot = c->GetFixtureB()->GetUserData().pointer != 0;
      if (!c->IsTouching() || a_robot == b_robot) continue;
      b2WorldManifold m;
      c->GetWorldManifold(&m);
      for (std::int32_t k = 0; k < c->GetManifold()->pointCount; ++k)
        stats.max_penetration = std::max(stats.max_penetration, -static_cast<double>(m.separations[k]));
    }
  }

  void substep() {
    const double accel_step = def.max_wheel_accel * dt;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      b2Body* body = bodies[i];
      const Pose seen = believed(i);
      const WheelCommand cmd = controller->command(i, seen);
      double want[2] = {cmd.left, cmd.right};
      if (physics.sensing.wheel_noise > 0.0)
        for (int w = 0; w < 2; ++w)
          want[w] += physics.sensing.wheel_noise *
                     core::counter_normal(physics.sensing.seed, 2 * i + static_cast<std::size_t>(w),
                                          static_cast<std::uint64_t>(substeps_done), core::Stream::wheel);
      const b2Vec2 fwd = body->GetWorldVector(b2Vec2(1.0f, 0.0f));
      const b2Vec2 side = body->GetWorldVector(b2Vec2(0.0f, 1.0f));
      for (int w = 0; w < 2; ++w) {
        double& set = set_speed[2 * i + static_cast<std::size_t>(w)];
        set += std::clamp(want[w] - set, -accel_step, accel_step);
        const float across = f((w == left_wheel ? 0.5 : -0.5) * def.wheel_base);
        const b2Vec2 point = body->GetWorldPoint(b2Vec2(0.0f, across));
        const double speed = b2Dot(body->GetLinearVelocityFromWorldPoint(point), fwd);
        const double force = std::clamp(def.wheel_gain * (set - speed), -def.wheel_force, def.wheel_force);
        stats.max_wheel_force = std::max(stats.max_wheel_force, std::fabs(force));
        body->ApplyForce(f(force) * fwd, point, false);
      }
      // no-slip: cancel the axle's sideways velocity, as far as friction allows
      const double mass = body->GetMass();
      const double lateral = b2Dot(body->GetLinearVelocity(), side);
      const double limit = def.lateral_friction * mass * physics.gravity * dt;
      const double impulse = std::clamp(-mass * lateral, -limit, limit);
      body->ApplyLinearImpulseToCenter(f(impulse) * side, false);
    }
    world.Step(f(dt), physics.velocity_iterations, physics.position_iterations);
    ++substeps_done;
    measure_penetration();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const Pose before = samples[i].pose;
      sample(i);
      stats.path_length[i] += std::hypot(samples[i].pose.x - before.x, samples[i].pose.y - before.y);
    }
  }
};

World::World(const PhysicsDef& physics, const RobotsDef& def, std::span<const Pose> start, const Arena& arena,
             std::unique_ptr<Controller> controller)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.controller = std::move(controller);
  w.physics = physics;
  w.def = def;
  w.arena = arena;
  w.dt = physics.period / physics.substeps;
  w.world.SetAllowSleeping(false);
  w.world.SetContactListener(&w);

  // arena walls: one static body, four edges
  b2BodyDef wall_def;
  b2Body* walls = w.world.CreateBody(&wall_def);
  const b2Vec2 corner[4] = {{f(arena.min_x), f(arena.min_y)}, {f(arena.max_x), f(arena.min_y)},
                            {f(arena.max_x), f(arena.max_y)}, {f(arena.min_x), f(arena.max_y)}};
  for (int k = 0; k < 4; ++k) {
    b2EdgeShape edge;
    edge.SetTwoSided(corner[k], corner[(k + 1) % 4]);
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.friction = f(def.friction);
    fd.userData.pointer = 0;
    walls->CreateFixture(&fd);
  }

  // obstacles: static fixtures on one more body; contacts with them count as wall contacts
  b2Body* fixed = w.world.CreateBody(&wall_def);
  for (const Obstacle& o : physics.obstacles) {
    b2FixtureDef fd;
    fd.friction = f(def.friction);
    fd.userData.pointer = 0;
    if (o.shape == ObstacleShape::circle) {
      b2CircleShape c;
      c.m_p = b2Vec2(f(o.center.x), f(o.center.y));
      c.m_radius = f(o.radius);
      fd.shape = &c;
      fixed->CreateFixture(&fd);
    } else if (o.shape == ObstacleShape::polyline) {
      for (std::size_t k = 0; k + 1 < o.points.size(); ++k) {
        b2EdgeShape e;
        e.SetTwoSided(b2Vec2(f(o.points[k].x), f(o.points[k].y)), b2Vec2(f(o.points[k + 1].x), f(o.points[k + 1].y)));
        fd.shape = &e;
        fixed->CreateFixture(&fd);
      }
    } else {
      b2Vec2 v[b2_maxPolygonVertices];
      const auto n = static_cast<std::int32_t>(std::min<std::size_t>(o.points.size(), b2_maxPolygonVertices));
      for (std::int32_t k = 0; k < n; ++k) v[k] = b2Vec2(f(o.points[static_cast<std::size_t>(k)].x), f(o.points[static_cast<std::size_t>(k)].y));
      b2PolygonShape p;
      p.Set(v, n);
      fd.shape = &p;
      fixed->CreateFixture(&fd);
    }
  }

  b2PolygonShape box;
  box.SetAsBox(f(def.length / 2.0), f(def.width / 2.0));
  b2CircleShape disc;
  disc.m_radius = f(def.radius);
  const double area = def.shape == Shape::box ? def.length * def.width : std::numbers::pi * def.radius * def.radius;
  const std::size_t n = start.size();
  w.samples.resize(n);
  w.set_speed.assign(2 * n, 0.0);
  w.stats.path_length.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = b2Vec2(f(start[i].x), f(start[i].y));
    bd.angle = f(start[i].theta);
    bd.allowSleep = false;
    b2Body* body = w.world.CreateBody(&bd);
    b2FixtureDef fd;
    fd.shape = def.shape == Shape::box ? static_cast<const b2Shape*>(&box) : &disc;
    fd.density = f(def.mass / area);
    fd.friction = f(def.friction);
    fd.restitution = f(def.restitution);
    fd.userData.pointer = i + 1;
    body->CreateFixture(&fd);
    w.bodies.push_back(body);
    w.sample(i);
    w.samples[i].target = {start[i].x, start[i].y};
  }
  w.drift.assign(n, Vec2{});
  w.sensor_error.assign(n, Pose{});
  for (std::size_t i = 0; i < n; ++i) w.measure(i);
}

World::~World() = default;

std::int32_t World::robots() const { return static_cast<std::int32_t>(impl_->bodies.size()); }

void World::set_target(std::int32_t i, Vec2 target) { impl_->samples[static_cast<std::size_t>(i)].target = target; }

void World::place(std::int32_t i, const Pose& pose) {
  const auto u = static_cast<std::size_t>(i);
  b2Body* body = impl_->bodies.at(u);
  body->SetTransform(b2Vec2(static_cast<float>(pose.x), static_cast<float>(pose.y)), static_cast<float>(pose.theta));
  body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  body->SetAngularVelocity(0.0f);
  impl_->set_speed[2 * u] = impl_->set_speed[2 * u + 1] = 0.0;
  impl_->sample(u);
  impl_->measure(u);  // the same draws as this period's measurement: they are keyed by the period
}

void World::advance() {
  impl_->controller->update(impl_->samples);
  for (std::int32_t s = 0; s < impl_->physics.substeps; ++s) impl_->substep();
  ++impl_->periods_done;
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) impl_->measure(i);
}

double World::time() const { return static_cast<double>(impl_->substeps_done) * impl_->dt; }

std::span<const RobotSample> World::samples() const { return impl_->samples; }

const WorldStats& World::stats() const { return impl_->stats; }

const Arena& World::arena() const { return impl_->arena; }

const Controller& World::controller() const { return *impl_->controller; }

}  // namespace vipro::physics
