// Binary <-> JSON Lines conversion; binary -> JSON Lines -> binary reproduces the bytes.
#include "dataset/convert.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dataset/dataset.hpp"
#include "dataset/motion.hpp"
#include "format.hpp"
#include "pushgn/io.hpp"
#include "pushgn/version.hpp"

namespace pushgn::data {

using nlohmann::json;

namespace {

std::string info_json(const PushInfo& info) {
  return json{{"push_index", info.push_index},
              {"target", info.target},
              {"steps", info.steps},
              {"target_touched", info.target_touched},
              {"tipped", info.tipped}}
      .dump();
}

std::uint32_t read_u32(const json& info, const char* key, const std::string& where) {
  const auto it = info.find(key);
  if (it == info.end()) throw Error(where + ": info: missing field \"" + key + "\"");
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(where + ": info." + key + ": expected an unsigned 32-bit integer");
  }
  return it->get<std::uint32_t>();
}

bool read_bool(const json& info, const char* key, const std::string& where) {
  const auto it = info.find(key);
  if (it == info.end()) throw Error(where + ": info: missing field \"" + key + "\"");
  if (!it->is_boolean()) throw Error(where + ": info." + key + ": expected true or false");
  return it->get<bool>();
}

std::uint32_t nearest_object(const PushRecord& r) {
  std::uint32_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.before.objects.size(); ++i) {
    const Vec3& p = r.before.objects[i].position;
    const double d = std::hypot(p[0] - r.push.endpoint[0], p[1] - r.push.endpoint[1]);
    if (d < best_d) best_d = d, best = static_cast<std::uint32_t>(i);
  }
  return best;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

bool looks_like_dataset(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[detail::kMagic.size()] = {};
  in.read(magic, sizeof magic);
  return in.gcount() == static_cast<std::streamsize>(sizeof magic) &&
         std::memcmp(magic, detail::kMagic.data(), sizeof magic) == 0;
}

ConvertReport dataset_to_jsonl(const std::string& dataset, const std::string& jsonl, const std::string& metadata_out,
                               const PusherOf& pusher_of) {
  Reader reader(dataset);
  if (!metadata_out.empty()) {
    std::ofstream meta(metadata_out, std::ios::binary);
    meta << reader.metadata_json();
    if (!meta.flush()) throw Error(metadata_out + ": write failed");
  }
  std::ofstream out(jsonl, std::ios::binary);
  if (!out) throw Error(jsonl + ": cannot create");
  ConvertReport report;
  Sample s;
  while (reader.next(s)) {
    if (pusher_of && !s.record.pusher) s.record.pusher = pusher_of(s.record);  // a version 2 record has its own
    std::string line = push_record_to_json(s.record);
    line.pop_back();  // the closing brace: "info" joins the record's object
    out << line << ",\"info\":" << info_json(s.info) << "}\n";
    ++report.pushes;
  }
  if (!out.flush()) throw Error(jsonl + ": write failed");
  return report;
}

namespace {

ConvertReport convert_jsonl(const std::string& jsonl, const std::string& dataset, const std::string& metadata_in) {
  std::ifstream in(jsonl, std::ios::binary);
  if (!in) throw Error(jsonl + ": cannot open push records");
  const std::string metadata =
      metadata_in.empty()
          ? json{{"generator", {{"name", "pushgn convert"}, {"version", kVersion}}}, {"converted_from", jsonl}}.dump()
          : read_text(metadata_in);
  // JSON push records describe boxes and poses only: version 1 holds all they say.
  Writer writer(dataset, metadata, 1);
  ConvertReport report;
  Sample s;
  std::string line;
  long long line_no = 0;
  long long last_scene = -1;
  std::uint32_t index_in_scene = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = jsonl + ":" + std::to_string(line_no);
    s.record = parse_push_record(line, jsonl, line_no);
    if (s.record.scene_id < -1) throw Error(where + ": scene: must not be negative");
    if (s.record.scene_id == -1) s.record.scene_id = line_no - 1;
    index_in_scene = s.record.scene_id == last_scene ? index_in_scene + 1 : 0;
    last_scene = s.record.scene_id;
    for (std::size_t i = 0; i < s.record.before.objects.size(); ++i) {
      if (!s.record.before.objects[i].name.empty()) {
        ++report.names_dropped;
        break;
      }
    }
    if (s.record.pusher) ++report.pushers_dropped;
    s.info = PushInfo{};
    s.info.scene = static_cast<std::uint64_t>(s.record.scene_id);
    const json doc = json::parse(line);  // valid: parse_push_record accepted it
    // parse_push_record normalises d; keep the stored numbers so a round trip is exact.
    for (int k = 0; k < 3; ++k) s.record.push.direction[k] = doc["push"]["direction"][k].get<double>();
    if (const auto it = doc.find("info"); it != doc.end()) {
      if (!it->is_object()) throw Error(where + ": info: expected a JSON object");
      s.info.push_index = read_u32(*it, "push_index", where);
      s.info.target = read_u32(*it, "target", where);
      s.info.steps = read_u32(*it, "steps", where);
      s.info.target_touched = read_bool(*it, "target_touched", where);
      s.info.tipped = read_bool(*it, "tipped", where);
    } else {
      ++report.info_derived;
      s.info.push_index = index_in_scene;
      s.info.target = nearest_object(s.record);
      s.info.tipped = any_tipped(s.record);
    }
    for (auto* scene : {&s.record.before, &s.record.after}) {
      for (Object& o : scene->objects) o.name.clear();
    }
    writer.write(s);
    ++report.pushes;
  }
  if (in.bad()) throw Error(jsonl + ": read error after line " + std::to_string(line_no));
  writer.close();
  return report;
}

}  // namespace

ConvertReport jsonl_to_dataset(const std::string& jsonl, const std::string& dataset, const std::string& metadata_in) {
  try {
    return convert_jsonl(jsonl, dataset, metadata_in);
  } catch (...) {
    std::remove(dataset.c_str());  // no half-written dataset is left behind
    throw;
  }
}

}  // namespace pushgn::data
