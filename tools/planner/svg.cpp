// Top-down SVG: world x to the right, world y up, 1 m = 600 px at most.
#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pushgn::cli {
namespace {

const char* const kPalette[] = {"#8c564b", "#ff7f0e", "#2ca02c", "#1f77b4", "#d62728",
                                "#9467bd", "#e377c2", "#bcbd22", "#17becf", "#7f7f7f"};

// A colour for object i: a colour word leading its name ("brown_box"), else the palette.
std::string colour(const Object& o, std::size_t i) {
  static const std::pair<const char*, const char*> words[] = {
      {"brown", "#8c564b"}, {"orange", "#ff7f0e"}, {"green", "#2ca02c"}, {"blue", "#1f77b4"},
      {"red", "#d62728"},   {"purple", "#9467bd"}, {"pink", "#e377c2"},  {"yellow", "#e6c700"},
      {"cyan", "#17becf"},  {"grey", "#7f7f7f"},   {"gray", "#7f7f7f"},  {"black", "#222222"}};
  for (const auto& [word, hex] : words) {
    if (o.name.rfind(word, 0) == 0) return hex;
  }
  return kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string num(double v, const char* format = "%.1f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

void TopDownSvg::extend(const Point2& p) {
  min_x_ = std::min(min_x_, p[0]);
  min_y_ = std::min(min_y_, p[1]);
  max_x_ = std::max(max_x_, p[0]);
  max_y_ = std::max(max_y_, p[1]);
}

void TopDownSvg::scene(const Scene& scene, Look look, bool labels, const std::vector<char>& only) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (!only.empty() && (i >= only.size() || !only[i])) continue;
    const Object& o = scene.objects[i];
    const Footprint f = footprint(o);
    Polygon p;
    p.points.assign(f.vertices.begin(), f.vertices.begin() + f.count);
    for (const Point2& q : p.points) extend(q);
    const std::string c = colour(o, i);
    p.stroke = c;
    if (look == Look::solid) {
      p.fill = c;
      p.fill_opacity = 0.85;
      p.stroke = "#222222";
      p.stroke_width = 1;
    } else if (look == Look::translucent) {
      p.fill = c;
      p.fill_opacity = 0.3;
      p.dashed = true;
    } else {
      p.fill = "none";
      p.stroke_width = 2.5;
    }
    polygons_.push_back(std::move(p));
    if (labels) labels_.push_back({{o.position[0], o.position[1]}, object_label(scene, i), 11});
  }
}

void TopDownSvg::push(const Vec3& start, const Push& push, const Pusher& pusher, int number) {
  Object body;
  body.position = start;
  const double n = std::hypot(push.direction[0], push.direction[1]);
  const double c = push.direction[0] / n, s = push.direction[1] / n;
  body.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
  body.size = {pusher.depth, pusher.width, pusher.height};
  const Footprint f = footprint(body);
  Polygon p;
  p.points.assign(f.vertices.begin(), f.vertices.begin() + f.count);
  for (const Point2& q : p.points) extend(q);
  p.fill = "#444444";
  p.fill_opacity = 0.25;
  p.stroke = "#111111";
  polygons_.push_back(std::move(p));
  arrows_.push_back({{start[0], start[1]}, {push.endpoint[0], push.endpoint[1]}});
  extend({push.endpoint[0], push.endpoint[1]});
  labels_.push_back({{start[0] - 0.035 * c, start[1] - 0.035 * s}, std::to_string(number), 14});
}

void TopDownSvg::obstacles(const Obstacles& obstacles) {
  for (const Object& b : obstacles.boxes) {
    const Footprint f = footprint(b);
    Polygon p;
    p.points.assign(f.vertices.begin(), f.vertices.begin() + f.count);
    for (const Point2& q : p.points) extend(q);
    p.fill = "#9e9e9e";
    p.fill_opacity = 0.6;
    p.stroke = "#555555";
    polygons_.push_back(std::move(p));
  }
  for (const TriangleMesh& m : obstacles.meshes) {
    for (const auto& t : m.triangles) {
      Polygon p;
      for (int k : t) p.points.push_back({m.vertices[k][0], m.vertices[k][1]});
      for (const Point2& q : p.points) extend(q);
      p.fill = "#9e9e9e";
      p.fill_opacity = 0.25;
      p.stroke = "#777777";
      p.stroke_width = 0.5;
      polygons_.push_back(std::move(p));
    }
  }
}

void TopDownSvg::region(const ReachRegion& r) {
  Polygon p;
  p.points = {{r.min[0], r.min[1]}, {r.max[0], r.min[1]}, {r.max[0], r.max[1]}, {r.min[0], r.max[1]}};
  for (const Point2& q : p.points) extend(q);
  p.fill = "none";
  p.stroke = "#3b7dd8";
  p.dashed = true;
  polygons_.insert(polygons_.begin(), std::move(p));
}

void TopDownSvg::frame(const ViewerFrame& frame) { frame_ = frame; }

void TopDownSvg::caption(const std::string& line) { captions_.push_back(line); }

std::string TopDownSvg::str() const {
  double x0 = min_x_, y0 = min_y_, x1 = max_x_, y1 = max_y_;
  if (x0 > x1) x0 = y0 = -0.5, x1 = y1 = 0.5;
  const double margin = 0.06;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double scale = std::min(600.0 / std::max(x1 - x0, 1e-3), 600.0 / std::max(y1 - y0, 1e-3)) * 1.0;
  // At least 640 px wide so that captions fit: widen the view around its centre.
  if ((x1 - x0) * scale < 640) {
    const double grow = 0.5 * (640 / scale - (x1 - x0));
    x0 -= grow, x1 += grow;
  }
  const double width = (x1 - x0) * scale, height = (y1 - y0) * scale;
  // Under the picture: the captions, then the frame's compass.
  const double captions_height = 18.0 * static_cast<double>(captions_.size()) + 10;
  const double text_height = captions_height + (frame_ ? 100.0 : 0.0);
  const auto sx = [&](double x) { return (x - x0) * scale; };
  const auto sy = [&](double y) { return (y1 - y) * scale; };
  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" +
         num(height + text_height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height + text_height) +
         "\" font-family=\"sans-serif\">\n";
  out +=
      "<defs><marker id=\"head\" viewBox=\"0 0 10 10\" refX=\"8\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
      "orient=\"auto-start-reverse\"><path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"#111111\"/></marker></defs>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + num(width) + "\" height=\"" + num(height + text_height) +
         "\" fill=\"#fbfaf6\"/>\n";
  // A 10 cm grid gives the picture its scale.
  for (double g = std::ceil(x0 * 10) / 10; g <= x1; g += 0.1) {
    out += "<line x1=\"" + num(sx(g)) + "\" y1=\"0\" x2=\"" + num(sx(g)) + "\" y2=\"" + num(height) +
           "\" stroke=\"#e6e3da\" stroke-width=\"1\"/>\n";
  }
  for (double g = std::ceil(y0 * 10) / 10; g <= y1; g += 0.1) {
    out += "<line x1=\"0\" y1=\"" + num(sy(g)) + "\" x2=\"" + num(width) + "\" y2=\"" + num(sy(g)) +
           "\" stroke=\"#e6e3da\" stroke-width=\"1\"/>\n";
  }
  for (const Polygon& p : polygons_) {
    out += "<polygon points=\"";
    for (const Point2& q : p.points) out += num(sx(q[0])) + "," + num(sy(q[1])) + " ";
    out += "\" fill=\"" + p.fill + "\" fill-opacity=\"" + num(p.fill_opacity, "%.2f") + "\" stroke=\"" + p.stroke +
           "\" stroke-width=\"" + num(p.stroke_width) + "\"" + (p.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
  }
  for (const Arrow& a : arrows_) {
    out += "<line x1=\"" + num(sx(a.from[0])) + "\" y1=\"" + num(sy(a.from[1])) + "\" x2=\"" + num(sx(a.to[0])) +
           "\" y2=\"" + num(sy(a.to[1])) + "\" stroke=\"#111111\" stroke-width=\"2.5\" marker-end=\"url(#head)\"/>\n";
  }
  for (const Label& l : labels_) {
    out += "<text x=\"" + num(sx(l.at[0])) + "\" y=\"" + num(sy(l.at[1]) + 0.35 * l.size) + "\" font-size=\"" +
           num(l.size) +
           "\" text-anchor=\"middle\" fill=\"#111111\" stroke=\"#fbfaf6\" stroke-width=\"3\" paint-order=\"stroke\">" +
           escape(l.text) + "</text>\n";
  }
  if (frame_) {
    // The viewer's axes under the captions, 40 px long.
    const double cx = 60, cy = height + captions_height + 50, len = 40;
    const auto axis = [&](const Vec3& v, const char* name) {
      const double ex = cx + len * v[0], ey = cy - len * v[1];
      out += "<line x1=\"" + num(cx) + "\" y1=\"" + num(cy) + "\" x2=\"" + num(ex) + "\" y2=\"" + num(ey) +
             "\" stroke=\"#3b7dd8\" stroke-width=\"2\" marker-end=\"url(#head)\"/>\n";
      out += "<text x=\"" + num(ex + 4 * v[0]) + "\" y=\"" + num(ey - 4 * v[1] + 4) +
             "\" font-size=\"11\" fill=\"#3b7dd8\">" + name + "</text>\n";
    };
    axis(frame_->right, "right");
    axis(frame_->forward, "forward");
  }
  double ty = height + 22;
  for (const std::string& c : captions_) {
    out += "<text x=\"10\" y=\"" + num(ty) + "\" font-size=\"13\" fill=\"#111111\">" + escape(c) + "</text>\n";
    ty += 18;
  }
  out += "</svg>\n";
  return out;
}

}  // namespace pushgn::cli
