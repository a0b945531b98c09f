// One pass over a dataset: displacement and rotation moments, moved-nothing and tipping shares.
#include "dataset/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "dataset/motion.hpp"
#include "pushgn/shape.hpp"

namespace pushgn::data {

void Moments::add(double x) {
  ++n_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_);
}

double Moments::stddev() const { return n_ < 2 ? 0.0 : std::sqrt(m2_ / static_cast<double>(n_)); }

namespace {

constexpr double kDegreesPerRadian = 57.295779513082321;

void add_to(MotionSummary& m, const Sample& s) {
  ++m.pushes;
  for (std::size_t i = 0; i < s.record.before.objects.size(); ++i) {
    const Object& b = s.record.before.objects[i];
    const Object& a = s.record.after.objects[i];
    m.position_cm.add(100.0 * position_change(b, a));
    m.orientation_deg.add(kDegreesPerRadian * orientation_change(b, a));
  }
  m.moved_nothing += moved_nothing(s.record) ? 1 : 0;
  m.tipped += s.info.tipped ? 1 : 0;
  m.target_touched += s.info.target_touched ? 1 : 0;
  m.steps.add(static_cast<double>(s.info.steps));
}

double share(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

nlohmann::json summary_json(const MotionSummary& m) {
  return {{"pushes", m.pushes},
          {"objects", m.position_cm.count()},
          {"position_change_cm", {{"mean", m.position_cm.mean()}, {"std", m.position_cm.stddev()}}},
          {"orientation_change_deg", {{"mean", m.orientation_deg.mean()}, {"std", m.orientation_deg.stddev()}}},
          {"share_moved_nothing", share(m.moved_nothing, m.pushes)},
          {"share_tipped", share(m.tipped, m.pushes)},
          {"share_target_touched", share(m.target_touched, m.pushes)},
          {"steps_per_push", {{"mean", m.steps.mean()}, {"std", m.steps.stddev()}}}};
}

// Column widths shared by the header and the rows.
constexpr const char* kHeaderFormat = "%-8s %10s  %-20s  %-24s  %13s  %7s  %7s\n";
constexpr const char* kRowFormat =
    "%-8s %10llu  %7.2f +/- %6.2f       %7.2f +/- %6.2f     %11.1f %%  %5.1f %%  %7.1f\n";

std::string summary_row(const std::string& label, const MotionSummary& m) {
  char line[256];
  std::snprintf(line, sizeof line, kRowFormat, label.c_str(), static_cast<unsigned long long>(m.pushes),
                m.position_cm.mean(), m.position_cm.stddev(), m.orientation_deg.mean(), m.orientation_deg.stddev(),
                100.0 * share(m.moved_nothing, m.pushes), 100.0 * share(m.tipped, m.pushes), m.steps.mean());
  return line;
}

// The q-quantile (nearest rank) of `values`; 0 when empty.
double quantile(std::vector<float> values, double q) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - (q > 0 ? 1 : 0);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

nlohmann::json shape_json(const ShapeSummary& m) {
  return {{"objects", m.position_cm.count()},
          {"position_change_cm", {{"mean", m.position_cm.mean()}, {"std", m.position_cm.stddev()}}},
          {"orientation_change_deg", {{"mean", m.orientation_deg.mean()}, {"std", m.orientation_deg.stddev()}}},
          {"target_position_change_cm",
           {{"pushes", m.target_position_cm.count()},
            {"mean", m.target_position_cm.mean()},
            {"std", m.target_position_cm.stddev()},
            {"p50", quantile(m.target_cm, 0.5)},
            {"p90", quantile(m.target_cm, 0.9)},
            {"p99", quantile(m.target_cm, 0.99)},
            {"max", quantile(m.target_cm, 1.0)}}},
          {"share_moved", share(m.moved, m.position_cm.count())},
          {"share_tipped", share(m.tipped, m.position_cm.count())}};
}

}  // namespace

const char* shape_pose(const Object& o) {
  switch (o.shape) {
    case ShapeKind::box:
      break;
    case ShapeKind::cylinder:
      return std::abs(o.rotation[8]) >= 0.70710678118654752 ? "standing cylinder" : "lying cylinder";
  }
  return "box";
}

double interaction_reach(const PushRecord& record, std::uint32_t target) {
  const std::vector<Object>& before = record.before.objects;
  const std::size_t n = before.size();
  // The pusher's swept strip as a footprint.
  const double width = record.pusher ? record.pusher->width : 0.10;
  const double back = bounding_radius(before[target]) + 0.15;
  const Vec3 d = record.push.direction, e = record.push.endpoint;
  const double ax = -d[1] * width / 2, ay = d[0] * width / 2;
  const double fx = e[0], fy = e[1], rx = e[0] - d[0] * back, ry = e[1] - d[1] * back;
  Footprint strip;  // counter-clockwise
  strip.count = 4;
  strip.vertices[0] = {rx - ax, ry - ay};
  strip.vertices[1] = {fx - ax, fy - ay};
  strip.vertices[2] = {fx + ax, fy + ay};
  strip.vertices[3] = {rx + ax, ry + ay};
  std::vector<Footprint> prints(n);
  for (std::size_t i = 0; i < n; ++i) prints[i] = footprint(before[i]);
  // Minimax distances from the seeds (the target and what the path touches) over all objects.
  std::vector<double> reach(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == target || footprint_gap(strip, prints[i]) <= 0) reach[i] = 0;
  }
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!done[i] && (best == n || reach[i] < reach[best])) best = i;
    }
    done[best] = 1;
    for (std::size_t j = 0; j < n; ++j) {
      if (done[j]) continue;
      const double via = std::max(reach[best], std::max(0.0, footprint_gap(prints[best], prints[j])));
      reach[j] = std::min(reach[j], via);
    }
  }
  double worst = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const Object& a = record.after.objects[i];
    const bool moved =
        position_change(before[i], a) >= kMovedDistance || orientation_change(before[i], a) >= kMovedAngle;
    if (moved && reach[i] > 0) worst = std::max(worst, reach[i]);
  }
  return worst;
}

void accumulate(DatasetStats& stats, const Sample& s) {
  add_to(stats.all, s);
  add_to(stats.by_object_count[static_cast<std::uint32_t>(s.record.before.objects.size())], s);
  stats.unsettled += s.info.unsettled ? 1 : 0;
  const double reach = interaction_reach(s.record, s.info.target);
  if (reach >= 0) {
    ++stats.reach.pushes;
    stats.reach.reach_cm.push_back(static_cast<float>(100.0 * reach));
  }
  for (std::size_t i = 0; i < s.record.before.objects.size(); ++i) {
    const Object& b = s.record.before.objects[i];
    const Object& a = s.record.after.objects[i];
    ShapeSummary& m = stats.by_shape[shape_pose(b)];
    const double moved = position_change(b, a), turned = orientation_change(b, a);
    m.position_cm.add(100.0 * moved);
    m.orientation_deg.add(kDegreesPerRadian * turned);
    if (i == s.info.target) {
      m.target_position_cm.add(100.0 * moved);
      m.target_cm.push_back(static_cast<float>(100.0 * moved));
    }
    m.moved += moved >= kMovedDistance || turned >= kMovedAngle ? 1 : 0;
    m.tipped += tilt_change(b, a) > kTippedTilt ? 1 : 0;
  }
}

DatasetStats dataset_stats(const std::string& path, const Split* only) {
  Reader reader(path);
  DatasetStats stats;
  Sample s;
  std::optional<std::uint64_t> last_scene;
  while (reader.next(s)) {
    if (only && split_of_scene(s.info.scene) != *only) continue;
    if (last_scene != s.info.scene) ++stats.scenes;
    last_scene = s.info.scene;
    accumulate(stats, s);
  }
  return stats;
}

std::string stats_to_json(const DatasetStats& stats) {
  nlohmann::json by_count = nlohmann::json::object();
  for (const auto& [n, m] : stats.by_object_count) by_count[std::to_string(n)] = summary_json(m);
  nlohmann::json by_shape = nlohmann::json::object();
  for (const auto& [name, m] : stats.by_shape) by_shape[name] = shape_json(m);
  nlohmann::json j = {{"scenes", stats.scenes},
                      {"all", summary_json(stats.all)},
                      {"by_object_count", by_count},
                      {"by_shape", by_shape},
                      {"share_unsettled", share(stats.unsettled, stats.all.pushes)},
                      {"interaction_reach_cm",
                       {{"pushes", stats.reach.pushes},
                        {"p50", quantile(stats.reach.reach_cm, 0.5)},
                        {"p90", quantile(stats.reach.reach_cm, 0.9)},
                        {"p99", quantile(stats.reach.reach_cm, 0.99)},
                        {"max", quantile(stats.reach.reach_cm, 1.0)}}}};
  return j.dump(2);
}

std::string stats_to_table(const DatasetStats& stats) {
  char header[256];
  std::snprintf(header, sizeof header, kHeaderFormat, "objects", "pushes", "position change (cm)",
                "orientation change (deg)", "moved nothing", "tipped", "steps");
  std::string out = header;
  for (const auto& [n, m] : stats.by_object_count) out += summary_row(std::to_string(n), m);
  out += summary_row("all", stats.all);
  // Boxes alone print Table II as before; with other shapes, a row per shape and pose follows.
  if (!stats.by_shape.empty() && !(stats.by_shape.size() == 1 && stats.by_shape.contains("box"))) {
    char line[256];
    std::snprintf(line, sizeof line, "\n%-18s %9s  %-20s  %-24s  %-20s  %7s  %7s  %s\n", "shape at start", "objects",
                  "position change (cm)", "orientation change (deg)", "pushed one (cm)", "moved", "tipped",
                  "pushed one p50 / p90 / p99 / max (cm)");
    out += line;
    for (const auto& [name, m] : stats.by_shape) {
      std::snprintf(line, sizeof line,
                    "%-18s %9llu  %7.2f +/- %6.2f       %7.2f +/- %6.2f     %7.2f +/- %6.2f   %5.1f %%  %5.1f %%\n",
                    name.c_str(), static_cast<unsigned long long>(m.position_cm.count()), m.position_cm.mean(),
                    m.position_cm.stddev(), m.orientation_deg.mean(), m.orientation_deg.stddev(),
                    m.target_position_cm.mean(), m.target_position_cm.stddev(),
                    100.0 * share(m.moved, m.position_cm.count()), 100.0 * share(m.tipped, m.position_cm.count()));
      std::string row = line;
      row.pop_back();  // the row goes on with the quantiles
      char q[96];
      std::snprintf(q, sizeof q, "  %.1f / %.1f / %.1f / %.1f\n", quantile(m.target_cm, 0.5),
                    quantile(m.target_cm, 0.9), quantile(m.target_cm, 0.99), quantile(m.target_cm, 1.0));
      out += row + q;
    }
    std::snprintf(line, sizeof line, "pushes recorded still moving: %.2f %%\n",
                  100.0 * share(stats.unsettled, stats.all.pushes));
    out += line;
  }
  char reach[256];
  std::snprintf(reach, sizeof reach,
                "interaction reach (the footprint gap motion crossed beyond the pusher's path): %.2f %% of pushes, "
                "p50 / p90 / p99 / max %.1f / %.1f / %.1f / %.1f cm\n",
                100.0 * share(stats.reach.pushes, stats.all.pushes), quantile(stats.reach.reach_cm, 0.5),
                quantile(stats.reach.reach_cm, 0.9), quantile(stats.reach.reach_cm, 0.99),
                quantile(stats.reach.reach_cm, 1.0));
  out += reach;
  return out;
}

}  // namespace pushgn::data
