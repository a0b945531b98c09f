// A dataset's physics in one line.
#include "physics_text.hpp"

#include <cstdio>
#include <optional>

namespace pushgn::cli {
namespace {

std::string value(const std::optional<datagen::Range>& r, double fixed) {
  char buf[64];
  if (r) {
    std::snprintf(buf, sizeof buf, "%g-%g (per scene)", r->lo, r->hi);
  } else {
    std::snprintf(buf, sizeof buf, "%g", fixed);
  }
  return buf;
}

}  // namespace

std::string physics_text(const datagen::GeneratorConfig& c) {
  return std::string(c.physics.elliptic_cones ? "elliptic" : "pyramidal") + " cones, friction " +
         value(c.randomization.friction, c.physics.friction) + ", density " +
         value(c.randomization.density, c.physics.density) + " kg/m^3, pusher depth " +
         value(c.randomization.pusher_depth, c.pusher.depth) + " x width " +
         value(c.randomization.pusher_width, c.pusher.width) + " m" +
         (c.scene.off_base > 0 ? ", boxes start off their base face with chance " + value({}, c.scene.off_base) : "");
}

}  // namespace pushgn::cli
