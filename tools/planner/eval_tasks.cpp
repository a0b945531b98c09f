// Evaluation tasks, plan execution in MuJoCo, and the straight-push heuristic.
#include "eval_tasks.hpp"

#include <algorithm>
#include <cmath>

#include "datagen/push_simulator.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"
#include "mujoco_outcome.hpp"

namespace pushgn::cli {

namespace {

// A relation of `kind` drawn uniformly: subject, and a reference other than it and than `avoid`.
Relation draw_relation(datagen::Rng& rng, int n, int subject, int avoid) {
  Relation r;
  r.kind = static_cast<RelationKind>(rng.integer(0, 5));
  r.subject = subject >= 0 ? subject : static_cast<int>(rng.integer(0, static_cast<std::uint64_t>(n - 1)));
  if (avoid < 0) {
    r.reference = static_cast<int>(rng.integer(0, static_cast<std::uint64_t>(n - 2)));
    if (r.reference >= r.subject) ++r.reference;
  } else {  // n >= 3: neither the subject nor `avoid`
    const int lo = std::min(r.subject, avoid), hi = std::max(r.subject, avoid);
    r.reference = static_cast<int>(rng.integer(0, static_cast<std::uint64_t>(n - 3)));
    if (r.reference >= lo) ++r.reference;
    if (r.reference >= hi) ++r.reference;
  }
  return r;
}

// Settled objects of `params`; a region too small for them is grown by a quarter, up to 4 times.
std::vector<Object> settled_objects(datagen::SceneParams params, const datagen::GeneratorConfig& config,
                                    const datagen::ScenePhysics& physics, datagen::Rng& rng) {
  for (int grow = 0;; ++grow) {
    try {
      datagen::PushSimulator sim(datagen::sample_objects(params, rng), physics, config.settle, config.shortcuts);
      sim.settle();
      std::vector<Object> objects;
      sim.read_objects(objects);
      return objects;
    } catch (const Error&) {
      if (grow == 4) throw;
      params.region_x *= 1.25, params.region_y *= 1.25;
    }
  }
}

// Turns the fixture box `b` into an L-shaped fixture inside its footprint: two arms a third of the
// box's width thick along its -y and -x sides. Appends the arms to `boxes` (for MuJoCo) and
// returns the L prism as a closed triangle mesh (for the planner), counter-clockwise outside.
TriangleMesh l_fixture(const Object& b, std::vector<Object>& boxes) {
  const double sx = b.size[0], sy = b.size[1], sz = b.size[2];
  const double ta = sy / 3, tb = sx / 3;  // thickness of the arm along x, of the arm along y
  const Mat3& r = b.rotation;
  auto world = [&](double x, double y, double z) {
    return Vec3{b.position[0] + r[0] * x + r[1] * y + r[2] * z, b.position[1] + r[3] * x + r[4] * y + r[5] * z,
                b.position[2] + r[6] * x + r[7] * y + r[8] * z};
  };
  Object arm_x = b, arm_y = b;
  arm_x.size = {sx, ta, sz};
  arm_x.position = world(0, -sy / 2 + ta / 2, 0);
  arm_y.size = {tb, sy - ta, sz};
  arm_y.position = world(-sx / 2 + tb / 2, ta / 2, 0);
  boxes.push_back(arm_x);
  boxes.push_back(arm_y);
  // The outline, counter-clockwise from above; vertex 3 is the reflex corner, which sees the whole
  // outline, so a fan from it triangulates the top and the bottom.
  const std::array<Point2, 6> outline{{{-sx / 2, -sy / 2},
                                       {sx / 2, -sy / 2},
                                       {sx / 2, -sy / 2 + ta},
                                       {-sx / 2 + tb, -sy / 2 + ta},
                                       {-sx / 2 + tb, sy / 2},
                                       {-sx / 2, sy / 2}}};
  TriangleMesh m;
  for (double z : {-sz / 2, sz / 2}) {
    for (const Point2& p : outline) m.vertices.push_back(world(p[0], p[1], z));
  }
  for (int k : {4, 5, 0, 1}) {
    m.triangles.push_back({3 + 6, k + 6, (k + 1) % 6 + 6});  // top, seen from above
    m.triangles.push_back({3, (k + 1) % 6, k});              // bottom, seen from below
  }
  for (int k = 0; k < 6; ++k) {  // sides: (a, b) along the outline, outward to its right
    const int a = k, c = (k + 1) % 6;
    m.triangles.push_back({a, c, c + 6});
    m.triangles.push_back({a, c + 6, a + 6});
  }
  return m;
}

// How far an object reaches from its centre on the table: an upright box's half diagonal (the
// heuristic's figure before cylinders, kept to the bit), otherwise its footprint's farthest vertex.
double table_reach(const Object& o) {
  if (o.shape == ShapeKind::box) return 0.5 * std::hypot(o.size[0], o.size[1]);
  const Footprint f = footprint(o);
  double reach = 0;
  for (int i = 0; i < f.count; ++i) {
    reach = std::max(reach, std::hypot(f.vertices[i][0] - o.position[0], f.vertices[i][1] - o.position[1]));
  }
  return reach;
}

}  // namespace

bool pusher_meets_fixture(const Vec3& start, const Vec3& end, const Pusher& pusher,
                          const std::vector<Object>& fixtures) {
  const double dx = end[0] - start[0], dy = end[1] - start[1], travel = std::hypot(dx, dy);
  const double yaw = travel > 0 ? std::atan2(dy, dx) : 0.0, c = std::cos(yaw), s = std::sin(yaw);
  Object swept;
  swept.position = {0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]), start[2]};
  swept.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
  swept.size = {pusher.depth + travel, pusher.width, pusher.height};
  const Footprint sf = footprint(swept);
  for (const Object& f : fixtures) {
    const double half_z = resting_height(f);  // half its vertical extent
    const bool heights_overlap = f.position[2] - half_z < start[2] + 0.5 * pusher.height &&
                                 f.position[2] + half_z > start[2] - 0.5 * pusher.height;
    if (heights_overlap && footprint_gap(sf, footprint(f)) < 0) return true;
  }
  return false;
}

const char* task_family_name(TaskFamily family) {
  switch (family) {
    case TaskFamily::basic:
      return "basic";
    case TaskFamily::clutter:
      return "clutter";
    case TaskFamily::compound:
      return "compound";
    case TaskFamily::noisy:
      return "noisy";
    case TaskFamily::obstacles:
      return "obstacles";
    case TaskFamily::shapes:
      return "shapes";
    case TaskFamily::crowded:
      return "crowded";
  }
  return "unknown";
}

TaskFamily parse_task_family(const std::string& name) {
  for (TaskFamily f : {TaskFamily::basic, TaskFamily::clutter, TaskFamily::compound, TaskFamily::noisy,
                       TaskFamily::obstacles, TaskFamily::shapes, TaskFamily::crowded}) {
    if (name == task_family_name(f)) return f;
  }
  throw Error("unknown task family '" + name + "' (basic, clutter, compound, noisy, obstacles, shapes or crowded)");
}

EvalTask make_task(const datagen::GeneratorConfig& config, TaskFamily family, std::uint64_t seed, std::uint64_t index) {
  if (family == TaskFamily::noisy) family = index % 2 == 0 ? TaskFamily::basic : TaskFamily::clutter;
  // The basic family keeps the stream of the evaluations before families; the others have their own.
  datagen::Rng rng(seed, index, static_cast<std::uint64_t>(family));
  EvalTask task;
  task.physics = datagen::draw_physics(config, rng);
  datagen::SceneParams params = config.scene;
  int fixtures = 0;
  if (family == TaskFamily::clutter) {
    params.min_objects = 6, params.max_objects = 10;
  } else if (family == TaskFamily::crowded) {
    params.min_objects = 15, params.max_objects = 30;
  } else if (family == TaskFamily::compound) {
    params.min_objects = 3, params.max_objects = 5;
  } else if (family == TaskFamily::obstacles) {
    // The fixtures are drawn as boxes of the scene (so nothing overlaps) and frozen after settling.
    fixtures = static_cast<int>(rng.integer(1, 3));
    params.min_objects = params.max_objects = static_cast<int>(rng.integer(2, 5)) + fixtures;
  } else if (family == TaskFamily::shapes) {
    params.min_objects = 2, params.max_objects = 6;
    params.cylinders = kShapesCylinderShare, params.lying = kShapesLyingShare;
  } else {
    params.min_objects = std::max(params.min_objects, 2);
    params.max_objects = std::max(params.max_objects, params.min_objects);
  }
  task.scene.objects = settled_objects(params, config, task.physics, rng);
  // The shapes family redraws (on the same stream) until a cylinder is among the objects.
  const auto has_cylinder = [&] {
    return std::any_of(task.scene.objects.begin(), task.scene.objects.end(),
                       [](const Object& o) { return o.shape == ShapeKind::cylinder; });
  };
  for (int redraw = 0; family == TaskFamily::shapes && !has_cylinder(); ++redraw) {
    if (redraw == 100) throw Error("shapes task: no cylinder in 100 draws");
    task.scene.objects = settled_objects(params, config, task.physics, rng);
  }
  if (fixtures > 0) {
    const std::size_t movable = task.scene.objects.size() - static_cast<std::size_t>(fixtures);
    task.obstacles.meshes.push_back(l_fixture(task.scene.objects[movable], task.fixtures));
    for (std::size_t i = movable + 1; i < task.scene.objects.size(); ++i) {
      task.fixtures.push_back(task.scene.objects[i]);
      task.obstacles.boxes.push_back(task.scene.objects[i]);
      task.obstacles.boxes.back().name = "fixture" + std::to_string(i - movable);
    }
    task.scene.objects.resize(movable);
  }
  const int n = static_cast<int>(task.scene.objects.size());
  for (int i = 0; i < n; ++i) {
    task.scene.objects[i].name =
        (task.scene.objects[i].shape == ShapeKind::cylinder ? "can" : "box") + std::to_string(i);
  }
  // Redraw until the goal does not hold yet; a scene where every goal holds keeps the last.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const Relation first = draw_relation(rng, n, -1, -1);
    task.goal.relations = {first};
    if (family == TaskFamily::compound)
      task.goal.relations.push_back(draw_relation(rng, n, first.subject, first.reference));
    if (!evaluate_goal(task.scene, task.scene, task.goal).satisfied) break;
  }
  return task;
}

Scene observe(const Scene& truth, const PoseNoise& noise, std::uint64_t seed, std::uint64_t task,
              std::uint64_t observation) {
  if (!noise.any()) return truth;
  datagen::Rng rng(seed, task, 1000 + observation);
  Scene seen = truth;
  for (Object& o : seen.objects) {
    const double dx = noise.position_m * rng.normal(), dy = noise.position_m * rng.normal();
    o = moved_on_table(o, dx, dy, noise.yaw_deg * M_PI / 180.0 * rng.normal());
  }
  return seen;
}

Scene execute_pushes(const EvalTask& task, const datagen::GeneratorConfig& config, const std::vector<Push>& pushes,
                     const std::vector<int>& targets, int* fixture_hits) {
  datagen::PushSimulator sim(task.scene.objects, task.physics, config.settle, config.shortcuts, task.fixtures);
  sim.settle();
  const Pusher pusher = task.physics.pusher;
  Scene now = task.scene;
  if (fixture_hits) *fixture_hits = 0;
  for (std::size_t k = 0; k < pushes.size(); ++k) {
    const int t = targets[k];
    const Vec3 start = push_start(now.objects[t], pushes[k], pusher);
    if (fixture_hits) *fixture_hits += pusher_meets_fixture(start, pushes[k].endpoint, pusher, task.fixtures);
    sim.push(start, pushes[k].endpoint, static_cast<std::uint32_t>(t));
    sim.read_objects(now.objects);
  }
  for (std::size_t i = 0; i < now.objects.size(); ++i) now.objects[i].name = task.scene.objects[i].name;
  return now;
}

Push heuristic_push(const Scene& scene, const Goal& goal, const Pusher& pusher, int& target) {
  const ViewerFrame frame = validated_frame(goal.frame, "heuristic");
  const Relation* r = &goal.relations.front();
  for (const Relation& rel : goal.relations) {
    if (!evaluate_relation(scene, rel, frame, goal.thresholds).holds) {
      r = &rel;
      break;
    }
  }
  target = r->subject;
  const Object& a = scene.objects[r->subject];
  const Object& b = scene.objects[r->reference];
  const double dx = a.position[0] - b.position[0], dy = a.position[1] - b.position[1];
  const double dist = std::max(std::hypot(dx, dy), 1e-9);
  const RelationResult now = evaluate_relation(scene, *r, frame, goal.thresholds);
  // Where the subject's centre should go.
  double gx = a.position[0], gy = a.position[1];
  if (is_directional(r->kind)) {
    const double centre = r->kind == RelationKind::right_of  ? 0.0
                          : r->kind == RelationKind::behind  ? 90.0
                          : r->kind == RelationKind::left_of ? 180.0
                                                             : -90.0;
    const double c = std::cos(centre * M_PI / 180), s = std::sin(centre * M_PI / 180);
    const Vec3 u{c * frame.right[0] + s * frame.forward[0], c * frame.right[1] + s * frame.forward[1], 0};
    // Far enough for the footprints to clear: the current distance, or both reaches plus 2 cm.
    const double clear = table_reach(a) + table_reach(b) + 0.02;
    const double reach = std::max(dist, clear);
    gx = b.position[0] + reach * u[0];
    gy = b.position[1] + reach * u[1];
  } else {
    // near: close the gap to half the threshold; apart: open it to 1.5 times the threshold.
    const double want =
        r->kind == RelationKind::near ? 0.5 * goal.thresholds.near_gap : 1.5 * goal.thresholds.apart_gap;
    const double move = now.gap - want;  // > 0: towards the reference
    gx = a.position[0] - move * dx / dist;
    gy = a.position[1] - move * dy / dist;
  }
  const double mx = gx - a.position[0], my = gy - a.position[1];
  const double m = std::hypot(mx, my);
  Push p;
  p.direction = m > 1e-9 ? Vec3{mx / m, my / m, 0} : Vec3{dx / dist, dy / dist, 0};
  // The box moves by (e + length/2 - its near side) along d: aim for m, within its footprint.
  const Footprint f = footprint(a);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < f.count; ++i) {
    const double t =
        (f.vertices[i][0] - a.position[0]) * p.direction[0] + (f.vertices[i][1] - a.position[1]) * p.direction[1];
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const double along = std::clamp(lo + m - 0.5 * pusher.depth, lo, hi);
  p.endpoint = {a.position[0] + along * p.direction[0], a.position[1] + along * p.direction[1], pusher.centre_z()};
  return p;
}

}  // namespace pushgn::cli
