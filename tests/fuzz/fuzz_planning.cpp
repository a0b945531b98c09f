// Fuzzes the planner's text readers: planning-scene documents, OBJ meshes and goal text; any
// input must parse or throw pushgn::Error. Relative mesh paths resolve against a folder that does
// not exist; an absolute one is read like any scene file's (a regular file under the OBJ limit).
#include <cstdint>
#include <string_view>

#include "pushgn/planner.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)pushgn::parse_planning_scene(text, "fuzz", "/nonexistent-pushgn-fuzz");
  } catch (const pushgn::Error&) {
  }
  try {
    (void)pushgn::parse_obj(text, "fuzz");
  } catch (const pushgn::Error&) {
  }
  static const pushgn::Scene scene = {{{"a", {0, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                                       {"b", {0.3, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                                       {"c", {0, 0.3, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}}}};
  try {
    (void)pushgn::parse_goal(text, scene);
  } catch (const pushgn::Error&) {
  }
  return 0;
}
