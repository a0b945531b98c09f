// Push records, JSON Lines: one {"objects_before","push","objects_after"[,"scene","names","pusher"]} per line.
#include "io/json_fields.hpp"
#include "io/json_locator.hpp"
#include "pushgn/io.hpp"

namespace pushgn {

using nlohmann::json;

namespace {

Scene read_objects(const json& j, const std::string& path, const detail::Where& where) {
  if (!j.is_array() || j.empty()) throw Error(where(path) + ": expected a non-empty array of objects");
  Scene s;
  for (std::size_t i = 0; i < j.size(); ++i)
    s.objects.push_back(detail::read_object(j[i], detail::child(path, i), where));
  return s;
}

// {"width": W, "depth": D}, each a number in validate_pusher's range; other keys are ignored.
Pusher read_pusher(const json& j, const detail::Where& where) {
  if (!j.is_object()) throw Error(where("pusher") + ": expected {\"width\": W, \"depth\": D} in metres");
  Pusher p;
  for (const auto& [key, value] : {std::pair{"width", &p.width}, std::pair{"depth", &p.depth}}) {
    const json& v = detail::member(j, "pusher", key, where);
    if (!v.is_number()) throw Error(where(detail::child("pusher", key)) + ": expected a number (metres)");
    *value = v.get<double>();
  }
  validate_pusher(p, where("pusher").c_str());
  return p;
}

}  // namespace

PushRecord parse_push_record(std::string_view text, const std::string& source, long long line) {
  const std::string prefix = source + ":" + std::to_string(line) + ": ";
  const detail::Where where = [&](const std::string& path) { return prefix + (path.empty() ? "record" : path); };
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) throw Error(prefix + "invalid JSON");
  PushRecord r;
  r.before = read_objects(detail::member(doc, "", "objects_before", where), "objects_before", where);
  r.after = read_objects(detail::member(doc, "", "objects_after", where), "objects_after", where);
  if (r.before.objects.size() != r.after.objects.size()) {
    throw Error(where("objects_after") + ": " + std::to_string(r.after.objects.size()) +
                " objects, objects_before has " + std::to_string(r.before.objects.size()));
  }
  for (std::size_t i = 0; i < r.before.objects.size(); ++i) {
    Object& b = r.before.objects[i];
    Object& a = r.after.objects[i];
    if (a.shape != b.shape) {
      throw Error(where(detail::child("objects_after", i)) + ": a " + shape_name(a.shape) + " after, a " +
                  shape_name(b.shape) + " before the push");
    }
    if (!a.friction) a.friction = b.friction;  // an object's material is its own before and after
    if (!a.mass) a.mass = b.mass;
  }
  const json& push = detail::member(doc, "", "push", where);
  r.push.direction = detail::read_numbers<3>(detail::member(push, "push", "direction", where), "push.direction", where);
  r.push.endpoint = detail::read_numbers<3>(detail::member(push, "push", "endpoint", where), "push.endpoint", where);
  r.push = validated_push(r.push, where("push"));
  if (doc.contains("scene")) {
    if (!doc["scene"].is_number_integer()) throw Error(where("scene") + ": expected an integer");
    r.scene_id = doc["scene"].get<long long>();
  }
  if (const auto it = doc.find("pusher"); it != doc.end()) r.pusher = read_pusher(*it, where);
  if (doc.contains("names")) {
    const json& names = doc["names"];
    if (!names.is_array() || names.size() != r.before.objects.size()) {
      throw Error(where("names") + ": expected an array of " + std::to_string(r.before.objects.size()) + " strings");
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!names[i].is_string()) throw Error(where(detail::child("names", i)) + ": expected a string");
      r.before.objects[i].name = r.after.objects[i].name = names[i].get<std::string>();
    }
  }
  return r;
}

std::string push_record_to_json(const PushRecord& r) {
  json before = json::array(), after = json::array(), names = json::array();
  bool named = false;
  for (const Object& o : r.before.objects) {
    before.push_back(detail::object_to_json(o, false));
    names.push_back(o.name);
    named = named || !o.name.empty();
  }
  for (const Object& o : r.after.objects) after.push_back(detail::object_to_json(o, false));
  json j;
  if (r.scene_id >= 0) j["scene"] = r.scene_id;
  if (named) j["names"] = names;
  j["objects_before"] = before;
  j["push"] = {{"direction", r.push.direction}, {"endpoint", r.push.endpoint}};
  j["objects_after"] = after;
  if (r.pusher) j["pusher"] = {{"width", r.pusher->width}, {"depth", r.pusher->depth}};
  return j.dump();
}

PushRecordReader::PushRecordReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw Error(path + ": cannot open push records");
}

bool PushRecordReader::next(PushRecord& record) {
  while (std::getline(in_, buffer_)) {
    ++line_;
    if (buffer_.find_first_not_of(" \t\r") == std::string::npos) continue;
    record = parse_push_record(buffer_, path_, line_);
    return true;
  }
  if (in_.bad()) throw Error(path_ + ": read error after line " + std::to_string(line_));
  return false;
}

}  // namespace pushgn
