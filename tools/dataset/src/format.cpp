// Encoding and decoding of the .pgnd header and push records.
#include "format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "pushgn/byte_io.hpp"
#include "pushgn/checksum.hpp"
#include "pushgn/io.hpp"
#include "pushgn/shape.hpp"

namespace pushgn::data::detail {
namespace {

constexpr std::size_t kHeaderCrcAt = 60;

void put_vec(std::vector<std::byte>& out, const Vec3& v) {
  for (double x : v) append_f64(out, x);
}
void put_mat(std::vector<std::byte>& out, const Mat3& m) {
  for (double x : m) append_f64(out, x);
}
// Whether x is +0.0 exactly (its bits all zero).
bool bits_zero(double x) { return std::bit_cast<std::uint64_t>(x) == 0; }

template <std::size_t N>
void get_array(std::span<const std::byte> in, std::size_t at, std::array<double, N>& v) {
  for (std::size_t i = 0; i < N; ++i) v[i] = load_f64(in, at + 8 * i);
}

// Rethrows a validation error with the record's location in front.
template <typename F>
void checked(const std::string& where, const std::string& field, F&& check) {
  try {
    check();
  } catch (const Error& e) {
    throw Error(where + ", " + field + e.what());
  }
}

}  // namespace

std::array<std::byte, kHeaderBytes> encode_header(const Header& h) {
  std::vector<std::byte> b;
  b.reserve(kHeaderBytes);
  for (unsigned char c : kMagic) b.push_back(static_cast<std::byte>(c));
  append_u32(b, h.version);
  append_u32(b, kHeaderBytes);
  append_u32(b, h.finished ? 1 : 0);
  append_u32(b, h.metadata_bytes);
  append_u64(b, h.pushes);
  append_u64(b, h.scenes);
  append_u64(b, h.record_bytes);
  append_u32(b, h.metadata_crc);
  append_u32(b, 0);
  append_u32(b, 0);
  append_u32(b, crc32(b));
  std::array<std::byte, kHeaderBytes> out{};
  std::memcpy(out.data(), b.data(), kHeaderBytes);
  return out;
}

Header decode_header(std::span<const std::byte, kHeaderBytes> b, const std::string& path) {
  if (std::memcmp(b.data(), kMagic.data(), kMagic.size()) != 0) {
    throw Error(path + ": not a pushgn dataset (bad magic; expected a .pgnd file)");
  }
  const std::uint32_t version = load_u32(b, 8);
  if (version < kOldestFormatVersion || version > kLatestFormatVersion) {
    throw Error(path + ": dataset format version " + std::to_string(version) + ", this build reads versions " +
                std::to_string(kOldestFormatVersion) + " to " + std::to_string(kLatestFormatVersion));
  }
  if (crc32(b.first(kHeaderCrcAt)) != load_u32(b, kHeaderCrcAt))
    throw Error(path + ": header checksum mismatch (corrupt header)");
  if (load_u32(b, 12) != kHeaderBytes)
    throw Error(path + ": header size " + std::to_string(load_u32(b, 12)) + ", expected 64");
  const std::uint32_t state = load_u32(b, 16);
  if (state > 1) throw Error(path + ": invalid header state " + std::to_string(state));
  Header h;
  h.version = version;
  h.finished = state == 1;
  h.metadata_bytes = load_u32(b, 20);
  h.pushes = load_u64(b, 24);
  h.scenes = load_u64(b, 32);
  h.record_bytes = load_u64(b, 40);
  h.metadata_crc = load_u32(b, 48);
  if (h.metadata_bytes > kMaxMetadataBytes)
    throw Error(path + ": metadata of " + std::to_string(h.metadata_bytes) + " bytes exceeds the 1 MiB limit");
  if (h.scenes > h.pushes) throw Error(path + ": header claims more scenes than pushes");
  return h;
}

RecordLayout record_layout(std::uint32_t version) {
  return version >= 2 ? RecordLayout{96, 296} : RecordLayout{80, 216};
}

void validate_sample(const Sample& s, const std::string& where, std::uint32_t version) {
  const std::size_t n = s.record.before.objects.size();
  if (n == 0) throw Error(where + ": no objects");
  if (n > kMaxObjects) throw Error(where + ": " + std::to_string(n) + " objects, the format allows at most 1024");
  if (s.record.after.objects.size() != n) {
    throw Error(where + ": " + std::to_string(n) + " objects before the push but " +
                std::to_string(s.record.after.objects.size()) + " after");
  }
  if (s.record.scene_id != -1 && static_cast<std::uint64_t>(s.record.scene_id) != s.info.scene) {
    throw Error(where + ": record.scene_id " + std::to_string(s.record.scene_id) + " differs from info.scene " +
                std::to_string(s.info.scene));
  }
  if (s.info.scene > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    throw Error(where + ": scene id too large");
  if (s.info.target >= n)
    throw Error(where + ": target " + std::to_string(s.info.target) + " is not an object index (" + std::to_string(n) +
                " objects)");
  checked(where, "push", [&] { (void)validated_push(s.record.push, ""); });
  if (!s.physics.empty() && s.physics.size() != n) {
    throw Error(where + ": physics of " + std::to_string(s.physics.size()) + " objects for " + std::to_string(n) +
                " objects");
  }
  if (s.record.pusher) checked(where, "pusher", [&] { validate_pusher(*s.record.pusher, ""); });
  bool any_unsettled = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Object& b = s.record.before.objects[i];
    const Object& a = s.record.after.objects[i];
    const std::string object = "object " + std::to_string(i);
    checked(where, object + " before", [&] { validate_object(b, ""); });
    checked(where, object + " after", [&] { validate_object(a, ""); });
    if (a.size != b.size) throw Error(where + ", " + object + ": size differs before and after the push");
    if (a.shape != b.shape) throw Error(where + ", " + object + ": shape differs before and after the push");
    if (version < 2 && b.shape != ShapeKind::box)
      throw Error(where + ", " + object + ": a " + shape_name(b.shape) + " needs dataset format version 2");
    if (s.physics.empty()) continue;
    const ObjectPhysics& p = s.physics[i];
    if (p.material_known) {
      for (double v : {p.friction, p.density, p.mass}) {
        if (!std::isfinite(v) || v <= 0)
          throw Error(where + ", " + object + ": friction, density and mass must be finite and > 0");
      }
      const double expected = p.density * volume(b);
      if (std::abs(p.mass - expected) > 1e-6 * p.mass) {
        throw Error(where + ", " + object + ": mass " + std::to_string(p.mass) + " kg is not density x volume (" +
                    std::to_string(expected) + " kg)");
      }
    }
    if (p.velocity_known) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(p.linear_velocity[k]) || !std::isfinite(p.angular_velocity[k]))
          throw Error(where + ", " + object + ": velocity is not finite");
      }
    }
    if (p.unsettled && !p.velocity_known) throw Error(where + ", " + object + ": unsettled without its velocity");
    any_unsettled = any_unsettled || p.unsettled;
  }
  if (version >= 2 && s.info.unsettled != any_unsettled)
    throw Error(where + ": the push's unsettled flag disagrees with its objects'");
}

void encode_record(const Sample& s, std::vector<std::byte>& out, std::uint32_t version) {
  const RecordLayout layout = record_layout(version);
  const std::size_t n = s.record.before.objects.size();
  const auto payload_bytes = static_cast<std::uint32_t>(layout.fixed_bytes + n * layout.object_bytes);
  const std::size_t start = out.size();
  append_u32(out, payload_bytes);
  append_u64(out, s.info.scene);
  append_u32(out, s.info.push_index);
  append_u32(out, s.info.target);
  append_u32(out, s.info.steps);
  const bool unsettled = version >= 2 && s.info.unsettled;
  append_u32(out, (s.info.target_touched ? kFlagTargetTouched : 0) | (s.info.tipped ? kFlagTipped : 0) |
                      (unsettled ? kFlagUnsettled : 0));
  append_u32(out, static_cast<std::uint32_t>(n));
  append_u32(out, 0);
  put_vec(out, s.record.push.direction);
  put_vec(out, s.record.push.endpoint);
  if (version >= 2) {
    append_f64(out, s.record.pusher ? s.record.pusher->width : 0.0);
    append_f64(out, s.record.pusher ? s.record.pusher->depth : 0.0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Object& b = s.record.before.objects[i];
    const Object& a = s.record.after.objects[i];
    const ObjectPhysics none;
    const ObjectPhysics& p = s.physics.empty() ? none : s.physics[i];
    if (version >= 2) {
      append_u32(out, static_cast<std::uint32_t>(b.shape));
      append_u32(out, (p.material_known ? kObjectMaterialKnown : 0) | (p.unsettled ? kObjectUnsettled : 0) |
                          (p.velocity_known ? kObjectVelocityKnown : 0));
    }
    put_vec(out, b.size);
    put_vec(out, b.position);
    put_mat(out, b.rotation);
    put_vec(out, a.position);
    put_mat(out, a.rotation);
    if (version >= 2) {
      put_vec(out, p.velocity_known ? p.linear_velocity : Vec3{});
      put_vec(out, p.velocity_known ? p.angular_velocity : Vec3{});
      append_f64(out, p.material_known ? p.friction : 0.0);
      append_f64(out, p.material_known ? p.density : 0.0);
      append_f64(out, p.material_known ? p.mass : 0.0);
    }
  }
  append_u32(out, crc32(std::span(out).subspan(start + 4, payload_bytes)));
}

std::uint32_t objects_in_payload(std::uint32_t payload_bytes, const std::string& where, std::uint32_t version) {
  const RecordLayout layout = record_layout(version);
  if (payload_bytes < layout.fixed_bytes + layout.object_bytes || payload_bytes > layout.max_payload_bytes() ||
      (payload_bytes - layout.fixed_bytes) % layout.object_bytes != 0) {
    throw Error(where + ": invalid record length " + std::to_string(payload_bytes) + " (corrupt file)");
  }
  return static_cast<std::uint32_t>((payload_bytes - layout.fixed_bytes) / layout.object_bytes);
}

void decode_payload(std::span<const std::byte> p, Sample& s, const std::string& where, std::uint32_t version) {
  const RecordLayout layout = record_layout(version);
  const std::uint32_t n = objects_in_payload(static_cast<std::uint32_t>(p.size()), where, version);
  if (load_u32(p, 24) != n)
    throw Error(where + ": object count " + std::to_string(load_u32(p, 24)) + " does not match the record length");
  const std::uint32_t flags = load_u32(p, 20);
  const std::uint32_t known_flags = kFlagTargetTouched | kFlagTipped | (version >= 2 ? kFlagUnsettled : 0);
  if ((flags & ~known_flags) != 0 || load_u32(p, 28) != 0) throw Error(where + ": unknown flags set");
  s.info.scene = load_u64(p, 0);
  s.info.push_index = load_u32(p, 8);
  s.info.target = load_u32(p, 12);
  s.info.steps = load_u32(p, 16);
  s.info.target_touched = (flags & kFlagTargetTouched) != 0;
  s.info.tipped = (flags & kFlagTipped) != 0;
  s.info.unsettled = (flags & kFlagUnsettled) != 0;
  get_array(p, 32, s.record.push.direction);
  get_array(p, 56, s.record.push.endpoint);
  // Version 1 records hold no pusher (the metadata's generator settings do); version 2 may.
  s.record.pusher.reset();
  if (version >= 2) {
    const double width = load_f64(p, 80), depth = load_f64(p, 88);
    const bool unknown = bits_zero(width) && bits_zero(depth);
    if (!unknown) s.record.pusher = Pusher{width, depth};
  }
  s.record.before.objects.resize(n);
  s.record.after.objects.resize(n);
  s.physics.assign(version >= 2 ? n : 0, ObjectPhysics{});
  for (std::uint32_t i = 0; i < n; ++i) {
    std::size_t at = layout.fixed_bytes + i * layout.object_bytes;
    Object& b = s.record.before.objects[i];
    Object& a = s.record.after.objects[i];
    b.name.clear();
    a.name.clear();
    b.shape = a.shape = ShapeKind::box;
    b.friction.reset(), b.mass.reset(), a.friction.reset(), a.mass.reset();
    if (version >= 2) {
      const std::uint32_t shape = load_u32(p, at), object_flags = load_u32(p, at + 4);
      if (shape > static_cast<std::uint32_t>(kLastShapeKind))
        throw Error(where + ", object " + std::to_string(i) + ": unknown shape " + std::to_string(shape));
      if ((object_flags & ~(kObjectMaterialKnown | kObjectUnsettled | kObjectVelocityKnown)) != 0)
        throw Error(where + ", object " + std::to_string(i) + ": unknown object flags set");
      b.shape = a.shape = static_cast<ShapeKind>(shape);
      ObjectPhysics& ph = s.physics[i];
      ph.material_known = (object_flags & kObjectMaterialKnown) != 0;
      ph.unsettled = (object_flags & kObjectUnsettled) != 0;
      ph.velocity_known = (object_flags & kObjectVelocityKnown) != 0;
      const std::size_t extra = at + 8 + 216;
      get_array(p, extra, ph.linear_velocity);
      get_array(p, extra + 24, ph.angular_velocity);
      ph.friction = load_f64(p, extra + 48);
      ph.density = load_f64(p, extra + 56);
      ph.mass = load_f64(p, extra + 64);
      // Unknown values are stored as +0.0, so that every file has one encoding.
      bool zeros = true;
      if (!ph.velocity_known) {
        for (int k = 0; k < 3; ++k)
          zeros = zeros && bits_zero(ph.linear_velocity[k]) && bits_zero(ph.angular_velocity[k]);
      }
      if (!ph.material_known) zeros = zeros && bits_zero(ph.friction) && bits_zero(ph.density) && bits_zero(ph.mass);
      if (!zeros) throw Error(where + ", object " + std::to_string(i) + ": values stored for unknown fields");
      if (ph.material_known) {  // the record's objects say what is known of them (Object::friction, mass)
        b.friction = a.friction = ph.friction;
        b.mass = a.mass = ph.mass;
      }
      at += 8;
    }
    get_array(p, at, b.size);
    get_array(p, at + 24, b.position);
    get_array(p, at + 48, b.rotation);
    a.size = b.size;
    get_array(p, at + 120, a.position);
    get_array(p, at + 144, a.rotation);
  }
  // A record that knows nothing of any object's physics reads back as one without it (Sample::physics).
  if (std::none_of(s.physics.begin(), s.physics.end(),
                   [](const ObjectPhysics& ph) { return ph.material_known || ph.velocity_known || ph.unsettled; }))
    s.physics.clear();
  if (s.info.scene > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    throw Error(where + ": scene id too large");
  s.record.scene_id = static_cast<long long>(s.info.scene);
  validate_sample(s, where, version);
}

}  // namespace pushgn::data::detail
