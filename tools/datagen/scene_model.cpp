// MJCF text and its compilation through MuJoCo's virtual file system (no temporary files).
#include "datagen/scene_model.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "datagen/cylinder_contacts.hpp"

namespace pushgn::datagen {
namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);  // exact round trip through MuJoCo's parser
  return buf;
}

// MuJoCo's XML loader keeps global state; compiling one model at a time is cheap insurance.
std::mutex& compile_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

std::string mjcf_geom_shape(const Object& o) {
  switch (o.shape) {
    case ShapeKind::box:
      return "type=\"box\" size=\"" + num(o.size[0] / 2) + " " + num(o.size[1] / 2) + " " + num(o.size[2] / 2) + "\"";
    case ShapeKind::cylinder:
      return "type=\"cylinder\" size=\"" + num(o.size[0] / 2) + " " + num(o.size[2] / 2) + "\" condim=\"6\"";
  }
  throw Error("MuJoCo: an object of unknown shape");
}

std::string scene_mjcf(const std::vector<Object>& objects, const ScenePhysics& p, const std::vector<Object>& fixtures) {
  const std::size_t n = objects.size(), f = fixtures.size();
  const bool per_object = !p.object_friction.empty();
  if (per_object && (p.object_friction.size() != n || p.object_density.size() != n))
    throw Error("MuJoCo scene: per-object material of " + std::to_string(p.object_friction.size()) + " objects for " +
                std::to_string(n));
  // Room for every pair in contact at once: box-table 4, box-box, pusher-box and box-fixture up
  // to 8 each. Beyond 10 objects not every pair can touch at once (the bound is quadratic: at 30
  // objects MuJoCo could not allocate its data): each object is given room for kMaxNeighbours
  // objects in contact, more than a plane packing of equal footprints allows (6); a scene that
  // overflows it fails its step with "contact buffer full" and is redrawn. Up to 10 objects the
  // bound, and so every model compiled, is unchanged.
  constexpr std::size_t kAllPairsUpTo = 10, kMaxNeighbours = 12;
  const std::size_t pairs = n <= kAllPairsUpTo ? n * (n - 1) / 2 : std::min(n * (n - 1) / 2, kMaxNeighbours * n / 2);
  const std::size_t contacts = 4 * n + 8 * pairs + 8 * n + 8 * n * f + 16;
  std::string x = "<mujoco model=\"pushgn-scene\">\n";
  x += "  <compiler angle=\"radian\"/>\n";
  // No equality constraints, limits, friction loss, actuators, sensors or passive forces exist in
  // this model: disabling them skips work without changing a single number. The sparse constraint
  // Jacobian computes the same quantities as the dense one (equal up to rounding) and is faster
  // here from three boxes on, as each contact row touches at most two bodies.
  x += "  <option timestep=\"" + num(p.timestep) + "\" jacobian=\"sparse\" cone=\"" +
       (p.elliptic_cones ? "elliptic" : "pyramidal") + "\">\n";
  x += "    <flag equality=\"disable\" frictionloss=\"disable\" limit=\"disable\" actuation=\"disable\" "
       "sensor=\"disable\" passive=\"disable\"/>\n";
  x += "  </option>\n";
  x += "  <size nconmax=\"" + std::to_string(contacts) + "\" njmax=\"" + std::to_string(4 * contacts) + "\"/>\n";
  x += "  <default><geom friction=\"" + num(p.friction) + " 0.005 0.0001\"/></default>\n";
  x += "  <worldbody>\n";
  x += "    <geom name=\"table\" type=\"plane\" size=\"0 0 1\" contype=\"" + std::to_string(kTableBits) +
       "\" conaffinity=\"" + std::to_string(kTableBits) + "\"/>\n";
  for (std::size_t i = 0; i < n; ++i) {
    x += "    <body name=\"box" + std::to_string(i) + "\">\n      <freejoint/>\n";
    const std::string material = per_object ? " density=\"" + num(p.object_density[i]) + "\" friction=\"" +
                                                  num(p.object_friction[i]) + " " + num(p.torsional) + " " +
                                                  num(p.rolling) + "\" priority=\"1\""
                                            : " density=\"" + num(p.density) + "\"";
    x += "      <geom " + mjcf_geom_shape(objects[i]) + material + " contype=\"" + std::to_string(kBoxBits) +
         "\" conaffinity=\"" + std::to_string(kBoxBits) + "\"/>\n    </body>\n";
  }
  x += "    <body name=\"pusher\" mocap=\"true\" pos=\"0 0 10\">\n";
  x += "      <geom type=\"box\" size=\"" + num(p.pusher.depth / 2) + " " + num(p.pusher.width / 2) + " " +
       num(p.pusher.height / 2) + "\" contype=\"" + std::to_string(kPusherBits) + "\" conaffinity=\"" +
       std::to_string(kPusherBits) + "\"/>\n    </body>\n";
  if (f > 0) {
    x += "    <body name=\"fixtures\">\n";
    for (const Object& o : fixtures) {
      mjtNum quat[4];
      mju_mat2Quat(quat, o.rotation.data());
      x += "      <geom " + mjcf_geom_shape(o) + " pos=\"" + num(o.position[0]) + " " + num(o.position[1]) + " " +
           num(o.position[2]) + "\" quat=\"" + num(quat[0]) + " " + num(quat[1]) + " " + num(quat[2]) + " " +
           num(quat[3]) + "\" contype=\"" + std::to_string(kBoxBits) + "\" conaffinity=\"" + std::to_string(kBoxBits) +
           "\"/>\n";
    }
    x += "    </body>\n";
  }
  x += "  </worldbody>\n</mujoco>\n";
  return x;
}

ModelPtr compile_mjcf(const std::string& xml) {
  install_cylinder_contacts();  // cylinders meet boxes and each other through our contacts, not libccd's
  static constexpr const char* kName = "scene.xml";
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: too large for a thread's stack
  char error[1024] = "";
  mjModel* model = nullptr;
  {
    const std::lock_guard<std::mutex> lock(compile_mutex());
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
      throw Error("MuJoCo: cannot create the in-memory model file");
    const int index = mj_findFileVFS(vfs.get(), kName);
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    model = mj_loadXML(kName, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
  }
  if (!model) throw Error(std::string("MuJoCo could not compile the scene model: ") + error);
  return ModelPtr(model);
}

}  // namespace pushgn::datagen
