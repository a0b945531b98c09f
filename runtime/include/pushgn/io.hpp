// JSON scene files and JSON Lines push records (docs/json-formats.md).
//
// Every reader validates: missing fields, wrong lengths, non-finite numbers, rotations that are
// not proper and orthonormal within 1e-3, sizes <= 0, zero or non-horizontal push directions,
// pushers outside [0.001, 1] m and (in scene files) two objects of one name are rejected with an
// Error naming the source, line and field.
#pragma once

#include <cstddef>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Parses a scene document {"objects":[...]}; `source` names it in errors.
Scene parse_scene(std::string_view text, const std::string& source = "<scene>");
// Reads and parses a scene file.
Scene load_scene(const std::string& path);
// Serialises a scene document (names included where set).
std::string scene_to_json(const Scene& scene);

// Parses one push-record line; `line` is its 1-based line number for errors.
PushRecord parse_push_record(std::string_view text, const std::string& source, long long line);
// Serialises one push record as a single line (no trailing newline).
std::string push_record_to_json(const PushRecord& record);

// Streams a JSON Lines file of push records, one at a time; blank lines are skipped.
class PushRecordReader {
 public:
  // Opens the file; throws Error if it cannot be read.
  explicit PushRecordReader(const std::string& path);
  // Reads the next record into `record`; false at end of file. Throws Error on a bad line.
  bool next(PushRecord& record);
  // Line number of the record last returned.
  long long line() const { return line_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string buffer_;
  long long line_ = 0;
};

// The largest friction coefficient and mass (kg) an object may be given (docs/json-formats.md).
inline constexpr double kMaxFriction = 5;
inline constexpr double kMaxMass = 1e4;

// Validates one object (finite values, proper orthonormal rotation, positive size, a cylinder's
// two equal diameters, friction in (0, kMaxFriction] and mass in (0, kMaxMass] where given);
// `where` prefixes the message.
void validate_object(const Object& object, const std::string& where);
// True when validate_object accepts the object; allocates nothing (for per-call checks).
bool is_valid_object(const Object& object);
// Validates that no two objects share a non-empty name (a goal naming it would be ambiguous);
// `where_name(i)` names object i's name field in the message, which names the other object too.
void validate_names(const Scene& scene, const std::function<std::string(std::size_t)>& where_name);
// Validates a rotation: finite, orthonormal within 1e-3, determinant +1.
void validate_rotation(const Mat3& rotation, const std::string& where);
// Validates a box size: finite and every edge > 0.
void validate_size(const Vec3& size, const std::string& where);
// Validates a push (finite, horizontal non-zero direction); returns it with d normalised.
Push validated_push(const Push& push, const std::string& where);

}  // namespace pushgn
#pragma GCC visibility pop
