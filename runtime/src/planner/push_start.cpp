// Where a push starts: the pusher's front face `approach` before the target's footprint.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pushgn/pusher.hpp"
#include "pushgn/shape.hpp"

namespace pushgn {

Vec3 push_start(const Object& target, const Push& push, const Pusher& pusher) {
  const double n = std::hypot(push.direction[0], push.direction[1]);
  if (!(n > 0) || !std::isfinite(n)) throw Error("push_start: push direction must be horizontal and non-zero");
  const double dx = push.direction[0] / n, dy = push.direction[1] / n;
  const Footprint f = footprint(target);
  // The footprint's nearest extent along d, measured from the endpoint.
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.count; ++i) {
    nearest =
        std::min(nearest, (f.vertices[i][0] - push.endpoint[0]) * dx + (f.vertices[i][1] - push.endpoint[1]) * dy);
  }
  const double back = nearest - pusher.approach - 0.5 * pusher.depth;
  return {push.endpoint[0] + back * dx, push.endpoint[1] + back * dy, pusher.centre_z()};
}

}  // namespace pushgn
