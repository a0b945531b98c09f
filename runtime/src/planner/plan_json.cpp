// The plan as JSON (docs/planner.md, "Output").
#include <cmath>

#include "io/json_fields.hpp"
#include "pushgn/planner.hpp"

namespace pushgn {

using nlohmann::json;

namespace {

std::string label(const Scene& scene, int i) {
  const std::string& n = scene.objects[i].name;
  return n.empty() ? std::to_string(i) : n;
}

json counts_json(const FilterCounts& c) {
  return {{"sampled", c.sampled},
          {"outside_reach", c.outside_reach},
          {"start_collision", c.start_collision},
          {"no_contact", c.no_contact},
          {"other_object_first", c.other_object_first},
          {"obstacle_in_path", c.obstacle_in_path},
          {"predicted", c.predicted},
          {"predicted_into_obstacle", c.predicted_into_obstacle}};
}

}  // namespace

std::string plan_to_json(const Plan& plan, const Scene& scene, const Goal& goal, const PlannerSetup& setup) {
  json pushes = json::array();
  for (const PlannedPush& p : plan.pushes) {
    json trajectory = json::array();
    for (const Vec3& w : p.trajectory.waypoints) trajectory.push_back(w);
    json objects = json::array();
    for (const Object& o : p.predicted.objects) objects.push_back(detail::object_to_json(o, true));
    const bool has_arm = p.trajectory.arm >= 0 && static_cast<std::size_t>(p.trajectory.arm) < setup.arms.size();
    pushes.push_back({{"target", label(scene, p.target)},
                      {"direction", p.push.direction},
                      {"endpoint", p.push.endpoint},
                      {"start", p.start},
                      {"length_m", p.length},
                      {"arm", has_arm ? json(setup.arms[p.trajectory.arm].name) : json(nullptr)},
                      {"hand_yaw_deg", p.trajectory.hand_yaw * 180.0 / M_PI},
                      {"arm_score", p.trajectory.arm_score},
                      {"trajectory", trajectory},
                      {"predicted_objects", objects}});
  }
  json relations = json::array();
  for (std::size_t i = 0; i < goal.relations.size() && i < plan.result.relations.size(); ++i) {
    const Relation& r = goal.relations[i];
    const RelationResult& res = plan.result.relations[i];
    json j = {{"relation", relation_to_string(r, scene)}, {"holds", res.holds}};
    j[is_directional(r.kind) ? "margin_deg" : "margin_m"] = res.margin;
    j["gap_m"] = res.gap;
    j["angle_deg"] = res.angle_deg;
    relations.push_back(j);
  }
  json stay = json::array();
  for (const StayPutResult& s : plan.result.stay_put) {
    stay.push_back(
        {{"object", label(scene, s.object)}, {"moved_m", s.moved}, {"turned_deg", s.turned_deg}, {"ok", s.ok}});
  }
  const json doc = {
      {"satisfied", plan.satisfied},
      {"robust", plan.robust},
      {"pushes", pushes},
      {"relations", relations},
      {"stay_put", {{"enabled", goal.stay_put}, {"objects", stay}}},
      {"utility", plan.utility},
      {"filtered", counts_json(plan.filtered)},
      {"expansions", plan.expansions},
      {"time_ms", plan.time_ms.total},
      {"time_breakdown_ms",
       {{"prefilter", plan.time_ms.prefilter}, {"predict", plan.time_ms.predict}, {"scoring", plan.time_ms.scoring}}}};
  return doc.dump(2);
}

}  // namespace pushgn
