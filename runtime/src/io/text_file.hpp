// Whole-file reads for the text formats (scene and planning-scene JSON, OBJ meshes).
#pragma once

#include <cstddef>
#include <string>

namespace pushgn::detail {

// Far above any real file: a scene of the most objects (256) is about 100 KB of JSON, and an OBJ
// obstacle of a million triangles about 60 MB.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{64} << 20;
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{256} << 20;

// The bytes of the regular file at `path`. Throws Error naming the file and `what` (e.g.
// "scene file") when it cannot be opened, is not a regular file (a directory, a FIFO or a
// device such as /dev/zero would never end), holds more than `max_bytes`, or cannot be read.
std::string read_text_file(const std::string& path, const char* what, std::size_t max_bytes);

}  // namespace pushgn::detail
