#include "datagen/cylinder_contacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>

#include "pushgn/types.hpp"

// MuJoCo's table of pair-wise collision functions: exported by libmujoco 2.2.2 (engine_collision_driver.h,
// MJAPI) but not declared in its public headers. Indexed by the lower geom type first.
extern "C" mjfCollision mjCOLLISIONFUNC[mjNGEOMTYPES][mjNGEOMTYPES];

namespace pushgn::datagen {
namespace {

constexpr int kSides = kCylinderContactSides;
constexpr int kMaxVertices = 2 * kSides;
constexpr int kMaxFaces = kSides + 2;
constexpr int kMaxEdges = 3 * kSides;
constexpr int kMaxAxes = kSides / 2 + 1;  // directions up to sign
constexpr int kMaxContacts = 8;
constexpr int kMaxLoop = kSides + kMaxFaces + 4;  // a clipped polygon gains at most one point per plane

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

// A convex polytope in world coordinates: vertices, faces as counter-clockwise vertex loops seen
// from outside, edges, and the face normals and edge directions up to sign (the SAT axes).
struct Polytope {
  int vertices = 0, faces = 0, edges = 0, face_axes = 0, edge_axes = 0;
  std::array<V3, kMaxVertices> v;
  std::array<V3, kMaxFaces> normal;                 // outward
  std::array<int, kMaxFaces + 1> loop_start{};      // face f's loop is loop[loop_start[f] .. loop_start[f + 1])
  std::array<int, 4 * kSides + 2 * kSides> loop{};  // side quads, then the two end polygons
  std::array<std::array<int, 2>, kMaxEdges> edge;
  std::array<int, kMaxEdges> edge_axis{};  // index into edge_dir
  std::array<V3, kMaxAxes> face_dir, edge_dir;
  V3 centre;
};

V3 column(const mjtNum* mat, int c) { return {mat[c], mat[3 + c], mat[6 + c]}; }

void add_face(Polytope& p, V3 n, std::initializer_list<int> vertices) {
  p.normal[p.faces] = n;
  int k = p.loop_start[p.faces];
  for (int i : vertices) p.loop[k++] = i;
  p.loop_start[++p.faces] = k;
}

void add_edge(Polytope& p, int a, int b, int axis) {
  p.edge[p.edges] = {a, b};
  p.edge_axis[p.edges++] = axis;
}

Polytope box_polytope(const mjtNum* pos, const mjtNum* mat, const mjtNum* half) {
  Polytope p;
  const V3 c{pos[0], pos[1], pos[2]};
  const V3 ax[3] = {column(mat, 0), column(mat, 1), column(mat, 2)};
  p.centre = c;
  for (int i = 0; i < 8; ++i) {  // vertex i has sign bits (x: 1, y: 2, z: 4)
    const double sx = i & 1 ? 1 : -1, sy = i & 2 ? 1 : -1, sz = i & 4 ? 1 : -1;
    p.v[i] = c + (sx * half[0]) * ax[0] + (sy * half[1]) * ax[1] + (sz * half[2]) * ax[2];
  }
  p.vertices = 8;
  add_face(p, ax[0], {1, 3, 7, 5});
  add_face(p, -1.0 * ax[0], {0, 4, 6, 2});
  add_face(p, ax[1], {2, 6, 7, 3});
  add_face(p, -1.0 * ax[1], {0, 1, 5, 4});
  add_face(p, ax[2], {4, 5, 7, 6});
  add_face(p, -1.0 * ax[2], {0, 2, 3, 1});
  for (int a = 0; a < 3; ++a) p.face_dir[a] = p.edge_dir[a] = ax[a];
  p.face_axes = p.edge_axes = 3;
  for (int i = 0; i < 8; ++i) {
    for (int a = 0; a < 3; ++a) {
      const int j = i | (1 << a);
      if (j != i) add_edge(p, i, j, a);
    }
  }
  return p;
}

// The prism has the cylinder's height and cross-section area, so its volume and mean radius match.
Polytope cylinder_polytope(const mjtNum* pos, const mjtNum* mat, double radius, double half_height) {
  Polytope p;
  const V3 c{pos[0], pos[1], pos[2]};
  const V3 ex = column(mat, 0), ey = column(mat, 1), axis = column(mat, 2);
  const double step = 2 * std::numbers::pi / kSides;
  const double vertex_radius = radius * std::sqrt(step / std::sin(step));
  p.centre = c;
  p.vertices = 2 * kSides;
  for (int i = 0; i < kSides; ++i) {
    const V3 rim = (vertex_radius * std::cos(i * step)) * ex + (vertex_radius * std::sin(i * step)) * ey;
    p.v[i] = c + rim - half_height * axis;           // bottom ring
    p.v[kSides + i] = c + rim + half_height * axis;  // top ring
  }
  for (int i = 0; i < kSides; ++i) {
    const int j = (i + 1) % kSides;
    const double a = (i + 0.5) * step;
    add_face(p, std::cos(a) * ex + std::sin(a) * ey, {i, j, kSides + j, kSides + i});
  }
  p.normal[p.faces] = axis;
  int k = p.loop_start[p.faces];
  for (int i = 0; i < kSides; ++i) p.loop[k++] = kSides + i;
  p.loop_start[++p.faces] = k;
  p.normal[p.faces] = -1.0 * axis;
  for (int i = kSides - 1; i >= 0; --i) p.loop[k++] = i;
  p.loop_start[++p.faces] = k;
  // Opposite sides are parallel (kSides is even): half the side normals and rim directions suffice.
  for (int i = 0; i < kSides / 2; ++i) {
    p.face_dir[i] = p.normal[i];
    p.edge_dir[i] = cross(axis, p.normal[i]);
  }
  p.face_dir[kSides / 2] = p.edge_dir[kSides / 2] = axis;
  p.face_axes = p.edge_axes = kSides / 2 + 1;
  for (int i = 0; i < kSides; ++i) {
    const int j = (i + 1) % kSides;
    add_edge(p, i, j, i % (kSides / 2));
    add_edge(p, kSides + i, kSides + j, i % (kSides / 2));
    add_edge(p, i, kSides + i, kSides / 2);
  }
  return p;
}

Polytope geom_polytope(const mjModel* m, const mjData* d, int g) {
  const mjtNum* pos = d->geom_xpos + 3 * g;
  const mjtNum* mat = d->geom_xmat + 9 * g;
  const mjtNum* size = m->geom_size + 3 * g;
  // install_cylinder_contacts registers only cylinder-box and cylinder-cylinder pairs.
  if (m->geom_type[g] == mjGEOM_BOX) return box_polytope(pos, mat, size);
  return cylinder_polytope(pos, mat, size[0], size[1]);
}

void project(const Polytope& p, V3 n, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int i = 0; i < p.vertices; ++i) {
    const double s = dot(p.v[i], n);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

// The least penetration found so far, with its axis oriented from a to b.
struct Axis {
  double depth = std::numeric_limits<double>::infinity();
  V3 n;
  int kind = 0;  // 0: a face of a, 1: a face of b, 2: an edge pair
  int edge_a = -1, edge_b = -1;
};

// false when the polytopes are separated along n by more than the margin.
bool test_axis(const Polytope& a, const Polytope& b, V3 n, int kind, int ea, int eb, double margin, Axis& best) {
  double alo, ahi, blo, bhi;
  project(a, n, alo, ahi);
  project(b, n, blo, bhi);
  const double forward = ahi - blo, backward = bhi - alo;  // overlap with b on the + or the - side
  const double depth = std::min(forward, backward);
  if (depth < -margin) return false;
  if (depth < best.depth) {
    best.depth = depth;
    best.n = forward <= backward ? n : -1.0 * n;
    best.kind = kind;
    best.edge_a = ea;
    best.edge_b = eb;
  }
  return true;
}

int face_towards(const Polytope& p, V3 n, bool most) {
  int best = 0;
  double value = most ? -2 : 2;
  for (int f = 0; f < p.faces; ++f) {
    const double s = dot(p.normal[f], n);
    if (most ? s > value : s < value) {
      value = s;
      best = f;
    }
  }
  return best;
}

// Clips a polygon to the half space dot(s, x) <= offset (Sutherland-Hodgman).
int clip(const std::array<V3, kMaxLoop>& in, int count, V3 s, double offset, std::array<V3, kMaxLoop>& out) {
  int k = 0;
  for (int i = 0; i < count && k < kMaxLoop - 1; ++i) {
    const V3 p = in[i], q = in[(i + 1) % count];
    const double dp = dot(s, p) - offset, dq = dot(s, q) - offset;
    if (dp <= 0) out[k++] = p;
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out[k++] = p + (dp / (dp - dq)) * (q - p);
  }
  return k;
}

struct Point {
  V3 pos;
  double depth;
};

// Up to kMaxContacts of the points: the deepest, then each time the one farthest from those taken.
int reduce(const std::array<Point, kMaxLoop>& in, int count, std::array<Point, kMaxContacts>& out) {
  if (count <= 0) return 0;
  std::array<bool, kMaxLoop> taken{};
  std::array<double, kMaxLoop> gap{};
  int first = 0;
  for (int i = 1; i < count; ++i) {
    if (in[i].depth > in[first].depth) first = i;
  }
  int n = 0;
  int next = first;
  for (int i = 0; i < count; ++i) gap[i] = std::numeric_limits<double>::infinity();
  while (n < kMaxContacts) {
    out[n++] = in[next];
    taken[next] = true;
    int far = -1;
    for (int i = 0; i < count; ++i) {
      if (taken[i]) continue;
      const V3 d = in[i].pos - in[next].pos;
      gap[i] = std::min(gap[i], dot(d, d));
      if (far < 0 || gap[i] > gap[far]) far = i;
    }
    if (far < 0 || gap[far] < 1e-14) break;  // all taken, or the rest coincide with taken points
    next = far;
  }
  return n;
}

void write_contact(mjContact& c, V3 pos, V3 n, double depth) {
  c = mjContact{};
  c.dist = -depth;
  c.pos[0] = pos.x;
  c.pos[1] = pos.y;
  c.pos[2] = pos.z;
  c.frame[0] = n.x;
  c.frame[1] = n.y;
  c.frame[2] = n.z;
}

// The incident face of `inc` clipped to the reference face of `ref`, whose outward normal is n.
int face_contacts(const Polytope& ref, const Polytope& inc, V3 n, double margin, bool flip, mjContact* con) {
  const int rf = face_towards(ref, n, true), inf = face_towards(inc, n, false);
  std::array<V3, kMaxLoop> poly, tmp;
  int count = 0;
  for (int k = inc.loop_start[inf]; k < inc.loop_start[inf + 1]; ++k) poly[count++] = inc.v[inc.loop[k]];
  const V3 rn = ref.normal[rf];
  const int r0 = ref.loop_start[rf], r1 = ref.loop_start[rf + 1];
  for (int k = r0; k < r1 && count > 0; ++k) {
    const V3 p = ref.v[ref.loop[k]], q = ref.v[ref.loop[k + 1 < r1 ? k + 1 : r0]];
    V3 s = cross(q - p, rn);
    const double len = norm(s);
    if (len < 1e-12) continue;
    s = (1 / len) * s;
    count = clip(poly, count, s, dot(s, p), tmp);
    poly = tmp;
  }
  const double plane = dot(rn, ref.v[ref.loop[r0]]);
  std::array<Point, kMaxLoop> points;
  int kept = 0;
  for (int i = 0; i < count; ++i) {
    const double depth = plane - dot(rn, poly[i]);
    if (depth >= -margin) points[kept++] = {poly[i] + (0.5 * depth) * rn, depth};
  }
  std::array<Point, kMaxContacts> chosen;
  const int n_out = reduce(points, kept, chosen);
  const V3 normal = flip ? -1.0 * rn : rn;
  for (int i = 0; i < n_out; ++i) write_contact(con[i], chosen[i].pos, normal, chosen[i].depth);
  return n_out;
}

// Closest points of segments p0-p1 and q0-q1.
void closest_points(V3 p0, V3 p1, V3 q0, V3 q1, V3& a, V3& b) {
  const V3 u = p1 - p0, v = q1 - q0, w = p0 - q0;
  const double uu = dot(u, u), uv = dot(u, v), vv = dot(v, v), uw = dot(u, w), vw = dot(v, w);
  const double den = uu * vv - uv * uv;
  double s = den > 1e-18 ? (uv * vw - vv * uw) / den : 0;
  s = std::clamp(s, 0.0, 1.0);
  double t = vv > 0 ? (uv * s + vw) / vv : 0;
  if (t < 0 || t > 1) {
    t = std::clamp(t, 0.0, 1.0);
    s = uu > 0 ? std::clamp((uv * t - uw) / uu, 0.0, 1.0) : 0;
  }
  a = p0 + s * u;
  b = q0 + t * v;
}

// The edge of p along direction index `axis` farthest along n.
int support_edge(const Polytope& p, int axis, V3 n) {
  int best = -1;
  double value = -std::numeric_limits<double>::infinity();
  for (int e = 0; e < p.edges; ++e) {
    if (p.edge_axis[e] != axis) continue;
    const double s = dot(p.v[p.edge[e][0]] + p.v[p.edge[e][1]], n);
    if (s > value) {
      value = s;
      best = e;
    }
  }
  return best;
}

}  // namespace

int cylinder_contacts(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const Polytope a = geom_polytope(m, d, g1), b = geom_polytope(m, d, g2);
  Axis face, edge;
  for (int i = 0; i < a.face_axes; ++i) {
    if (!test_axis(a, b, a.face_dir[i], 0, -1, -1, margin, face)) return 0;
  }
  for (int i = 0; i < b.face_axes; ++i) {
    if (!test_axis(a, b, b.face_dir[i], 1, -1, -1, margin, face)) return 0;
  }
  for (int i = 0; i < a.edge_axes; ++i) {
    for (int j = 0; j < b.edge_axes; ++j) {
      V3 n = cross(a.edge_dir[i], b.edge_dir[j]);
      const double len = norm(n);
      if (len < 1e-6) continue;  // parallel edges: their axis is a face axis already tested
      if (!test_axis(a, b, (1 / len) * n, 2, i, j, margin, edge)) return 0;
    }
  }
  // Prefer a face contact unless an edge pair is clearly shallower, so that resting contacts do not
  // flicker between the two (the tolerances of Box2D and Bullet's box-box).
  if (edge.depth < 0.95 * face.depth - 5e-4) {
    const int ea = support_edge(a, edge.edge_a, edge.n), eb = support_edge(b, edge.edge_b, -1.0 * edge.n);
    V3 pa, pb;
    closest_points(a.v[a.edge[ea][0]], a.v[a.edge[ea][1]], b.v[b.edge[eb][0]], b.v[b.edge[eb][1]], pa, pb);
    write_contact(con[0], 0.5 * (pa + pb), edge.n, edge.depth);
    return 1;
  }
  // The reference face belongs to the polytope whose face gave the axis; its outward normal points
  // at the other one. MuJoCo wants the normal from g1 to g2.
  if (face.kind == 0) return face_contacts(a, b, face.n, margin, false, con);
  return face_contacts(b, a, -1.0 * face.n, margin, true, con);
}

void install_cylinder_contacts() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mj_version() != 222)
      throw Error("cylinder contacts: written for MuJoCo 2.2.2, found " + std::to_string(mj_version()));
    mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_BOX] = cylinder_contacts;
    mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_CYLINDER] = cylinder_contacts;
  });
}

}  // namespace pushgn::datagen
