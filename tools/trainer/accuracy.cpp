// Table III statistics.
#include "trainer/accuracy.hpp"

#include <cmath>
#include <cstdio>

#include "dataset/stats.hpp"
#include "pushgn/geometry.hpp"

namespace pushgn::eval {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double ratio(double num, double den) { return den > 0 ? num / den : 0.0; }

std::string row(const char* label, const ErrorGroup& g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-22s %8lld  %6.3f +/- %6.3f   %6.3f +/- %6.3f   %7.3f +/- %7.3f   %7.3f +/- %7.3f\n",
                label, g.position_cm.count(), g.position_cm.mean(), g.position_cm.std(), g.baseline_position_cm.mean(),
                g.baseline_position_cm.std(), g.orientation_deg.mean(), g.orientation_deg.std(),
                g.baseline_orientation_deg.mean(), g.baseline_orientation_deg.std());
  return buf;
}

std::string relative_row(const ErrorGroup& g) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%-22s %8s  %6.1f %%                              %7.1f %%\n", "  relative to change",
                "", 100 * ratio(g.position_cm.mean(), g.baseline_position_cm.mean()),
                100 * ratio(g.orientation_deg.mean(), g.baseline_orientation_deg.mean()));
  return buf;
}

}  // namespace

void RunningStats::add(double x) {
  ++n_;
  const double d = x - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (x - mean_);
}

double RunningStats::std() const { return n_ > 0 ? std::sqrt(m2_ / static_cast<double>(n_)) : 0.0; }

nlohmann::json RunningStats::to_json() const { return {{"mean", mean()}, {"std", std()}}; }

nlohmann::json ErrorGroup::to_json() const {
  return {{"objects", position_cm.count()},
          {"position_error_cm", position_cm.to_json()},
          {"orientation_error_deg", orientation_deg.to_json()},
          {"baseline_no_change",
           {{"position_error_cm", baseline_position_cm.to_json()},
            {"orientation_error_deg", baseline_orientation_deg.to_json()}}},
          {"relative_to_mean_change",
           {{"position", ratio(position_cm.mean(), baseline_position_cm.mean())},
            {"orientation", ratio(orientation_deg.mean(), baseline_orientation_deg.mean())}}}};
}

void AccuracyTable::add(const Scene& before, const Scene& truth, const Scene& predicted) {
  const std::size_t n = before.objects.size();
  if (truth.objects.size() != n || predicted.objects.size() != n) {
    throw Error("accuracy: push with " + std::to_string(n) + " objects before, " +
                std::to_string(truth.objects.size()) + " after and " + std::to_string(predicted.objects.size()) +
                " predicted");
  }
  const int count = static_cast<int>(n);
  ErrorGroup& count_all = by_count_all_[count];
  ErrorGroup& count_moved = by_count_moved_[count];
  ++all_.pushes;
  ++count_all.pushes;
  for (std::size_t i = 0; i < n; ++i) {
    const Object &b = before.objects[i], &t = truth.objects[i], &p = predicted.objects[i];
    const double pos = 100 * distance(p.position, t.position), base_pos = 100 * distance(b.position, t.position);
    // A cylinder's orientation is its axis line (orientation_change, docs/model.md "Shape inputs").
    const double rot = kDegPerRad * orientation_change(t, p);
    const double base_rot = kDegPerRad * orientation_change(t, b);
    const bool moved = distance(b.position, t.position) > kMovedThreshold;
    const char* shape = data::shape_pose(b);  // its shape and pose before the push
    any_cylinder_ = any_cylinder_ || b.shape != ShapeKind::box;
    ErrorGroup& shape_all = by_shape_all_[shape];
    ErrorGroup& shape_moved = by_shape_moved_[shape];
    ++shape_all.pushes;  // here: objects of the kind, not pushes
    for (ErrorGroup* g : {&all_, &count_all, &shape_all, moved ? &moved_ : nullptr, moved ? &count_moved : nullptr,
                          moved ? &shape_moved : nullptr}) {
      if (!g) continue;
      g->position_cm.add(pos);
      g->orientation_deg.add(rot);
      g->baseline_position_cm.add(base_pos);
      g->baseline_orientation_deg.add(base_rot);
    }
  }
}

nlohmann::json AccuracyTable::to_json() const {
  nlohmann::json j = all_.to_json();
  j["pushes"] = all_.pushes;
  j["moved_over_1cm"] = moved_.to_json();
  nlohmann::json per_count = nlohmann::json::object();
  for (const auto& [count, g] : by_count_all_) {
    nlohmann::json c = g.to_json();
    c["pushes"] = g.pushes;
    c["moved_over_1cm"] = by_count_moved_.at(count).to_json();
    per_count[std::to_string(count)] = c;
  }
  j["per_object_count"] = per_count;
  if (any_cylinder_) {
    nlohmann::json per_shape = nlohmann::json::object();
    for (const auto& [shape, g] : by_shape_all_) {
      nlohmann::json c = g.to_json();
      c["objects"] = g.pushes;
      const auto moved = by_shape_moved_.find(shape);
      c["moved_over_1cm"] = moved != by_shape_moved_.end() ? moved->second.to_json() : ErrorGroup{}.to_json();
      per_shape[shape] = c;
    }
    j["per_shape"] = per_shape;
  }
  return j;
}

std::string AccuracyTable::to_text() const {
  std::string s = "pushes: " + std::to_string(all_.pushes) + "\n\n";
  s += "                        objects   position error (cm)                  orientation error (deg)\n";
  s += "                                  model            no change           model              no change\n";
  s += row("all objects", all_) + relative_row(all_);
  s += row("moved > 1 cm", moved_) + relative_row(moved_);
  s += "\nper object count (pushes; all objects, then moved > 1 cm):\n";
  for (const auto& [count, g] : by_count_all_) {
    const std::string label =
        std::to_string(count) + (count == 1 ? " object" : " objects") + " (" + std::to_string(g.pushes) + ")";
    s += row(label.c_str(), g) + row("  moved > 1 cm", by_count_moved_.at(count));
  }
  if (any_cylinder_) {
    s += "\nper shape (objects; all, then moved > 1 cm):\n";
    for (const auto& [shape, g] : by_shape_all_) {
      const std::string label = shape + " (" + std::to_string(g.pushes) + ")";
      s += row(label.c_str(), g) + relative_row(g);
      const auto moved = by_shape_moved_.find(shape);
      if (moved != by_shape_moved_.end()) s += row("  moved > 1 cm", moved->second) + relative_row(moved->second);
    }
  }
  return s;
}

}  // namespace pushgn::eval
