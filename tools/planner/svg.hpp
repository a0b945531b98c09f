// Top-down SVG pictures of scenes, pushes and obstacles (pushgn plan --svg, pushgn render).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushgn/planner.hpp"

namespace pushgn::cli {

enum class Look {
  solid,        // filled, opaque: the scene before
  translucent,  // filled, see-through, dashed outline: a predicted scene
  outline,      // outline only: the true scene after
};

// Collects shapes in world coordinates, then fits them into one picture (x right, y up).
class TopDownSvg {
 public:
  // Object footprints of a scene, coloured per object (a colour word in the name wins); with
  // `only`, just the objects it marks.
  void scene(const Scene& scene, Look look, bool labels, const std::vector<char>& only = {});
  // A push: the pusher at its start, an arrow from the start to the endpoint, a step number.
  void push(const Vec3& start, const Push& push, const Pusher& pusher, int number);
  // Static obstacles in grey.
  void obstacles(const Obstacles& obstacles);
  // The reachable region, dashed.
  void region(const ReachRegion& region);
  // The viewer frame's right and forward axes, drawn in a corner.
  void frame(const ViewerFrame& frame);
  // A line of text under the picture.
  void caption(const std::string& line);
  // The SVG document.
  std::string str() const;

 private:
  struct Polygon {
    std::vector<Point2> points;
    std::string fill, stroke;
    double fill_opacity = 1, stroke_width = 1.5;
    bool dashed = false;
  };
  struct Label {
    Point2 at;
    std::string text;
    double size = 12;
  };
  struct Arrow {
    Point2 from, to;
  };
  void extend(const Point2& p);

  std::vector<Polygon> polygons_;
  std::vector<Label> labels_;
  std::vector<Arrow> arrows_;
  std::vector<std::string> captions_;
  std::optional<ViewerFrame> frame_;
  double min_x_ = 1e300, min_y_ = 1e300, max_x_ = -1e300, max_y_ = -1e300;
};

}  // namespace pushgn::cli
