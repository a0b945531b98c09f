// The loop of `pushgn eval`: read, filter, predict in chunks, compare.
#include "trainer/evaluate.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "dataset/motion.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace pushgn::eval {
namespace {

constexpr std::size_t kChunk = 512;  // pushes predicted per call

}  // namespace

void check_request(const EvalRequest& request) {
  if (request.split != "all" && request.split != "train" && request.split != "validation" && request.split != "test") {
    throw Error("split: expected all, train, validation or test, got '" + request.split + "'");
  }
  if (request.boxes != "all" && request.boxes != "off-base" && request.boxes != "base") {
    throw Error("boxes: expected all, off-base or base, got '" + request.boxes + "'");
  }
  if (request.pusher) validate_pusher(*request.pusher, "pusher");
}

EvalResult evaluate(Predictor& predictor, const EvalRequest& request, EvalWorkers* workers) {
  EvalWorkers one_process;
  EvalWorkers& team = workers ? *workers : one_process;
  const int rank = team.rank(), size = team.size();
  if (size < 1 || rank < 0 || rank >= size)
    throw Error("eval: process " + std::to_string(rank) + " of " + std::to_string(size));
  check_request(request);
  const std::optional<data::Split> split = parse_split_option(request.split);
  PushSource source(request.data, split,
                    request.allow_unfinished ? data::OpenMode::allow_unfinished : data::OpenMode::finished_only);
  EvalResult result;
  std::vector<PushRecord> records;
  std::vector<Scene> scenes, predicted;
  std::vector<Push> pushes;
  std::vector<Pusher> pusher_sizes;
  std::optional<ScenePushers> pushers;  // a model with pusher inputs gets each push's own
  if (predictor.model().architecture().pusher_inputs) {
    pushers.emplace(source.metadata_json(), request.data, request.pusher, request.pusher_option);
  }
  std::vector<double> poses;
  long long chunk = 0, seen = 0;
  auto flush = [&] {
    const int owner = static_cast<int>(chunk++ % size);
    std::size_t objects = 0;
    for (const PushRecord& r : records) objects += r.before.objects.size();
    poses.resize(objects * EvalWorkers::kPoseValues);
    if (owner == rank) {
      scenes.clear();
      pushes.clear();
      for (const PushRecord& r : records) {
        scenes.push_back(r.before);
        pushes.push_back(r.push);
      }
      predictor.predict(scenes, pushes, pusher_sizes, predicted);
      if (rank != 0) {
        double* at = poses.data();
        for (const Scene& s : predicted) {
          for (const Object& o : s.objects) {
            at = std::copy(o.position.begin(), o.position.end(), at);
            at = std::copy(o.rotation.begin(), o.rotation.end(), at);
          }
        }
        team.send_poses(poses);
      }
    } else if (rank == 0) {
      // Another process predicted this chunk: its poses on the scenes before (what the predictor
      // returns: the input's objects at their predicted poses).
      team.receive_poses(owner, poses);
      predicted.resize(records.size());
      const double* at = poses.data();
      for (std::size_t i = 0; i < records.size(); ++i) {
        predicted[i] = records[i].before;
        for (Object& o : predicted[i].objects) {
          std::copy(at, at + 3, o.position.begin());
          std::copy(at + 3, at + 12, o.rotation.begin());
          at += EvalWorkers::kPoseValues;
        }
      }
    }
    if (rank == 0) {
      for (std::size_t i = 0; i < records.size(); ++i)
        result.table.add(records[i].before, records[i].after, predicted[i]);
    }
    seen += static_cast<long long>(records.size());
    records.clear();
    pusher_sizes.clear();
  };
  const bool all_boxes = request.boxes == "all", off_base = request.boxes == "off-base";
  for (PushRecord r; source.next(r);) {
    if (!all_boxes && data::any_off_base(r.before) != off_base) continue;
    if (pushers) pusher_sizes.push_back(pushers->of(r, source.line()));
    if (request.hide_material) {
      for (Object& o : r.before.objects) o.friction.reset(), o.mass.reset();
    }
    records.push_back(std::move(r));
    if (records.size() == kChunk) flush();
  }
  if (!records.empty()) flush();
  if (seen == 0) {
    throw Error(request.data + ": no pushes" + (split ? " in split " + request.split : std::string()) +
                (all_boxes ? std::string() : " with --boxes " + request.boxes));
  }
  result.data_finished = source.finished();
  result.mirror_average = predictor.options().mirror_average;
  result.precision = predictor.options().precision;
  return result;
}

nlohmann::json result_json(const EvalResult& result, const EvalRequest& request) {
  nlohmann::json j = result.table.to_json();
  j["data"] = request.data;
  j["split"] = request.split;
  j["boxes"] = request.boxes;
  j["data_finished"] = result.data_finished;
  j["mirror_average"] = result.mirror_average;
  j["precision"] = precision_name(result.precision);
  j["material"] = request.hide_material ? "hidden" : "as recorded";
  j["pusher"] = request.pusher ? nlohmann::json{{"width", request.pusher->width}, {"depth", request.pusher->depth}}
                               : nlohmann::json(nullptr);
  return j;
}

}  // namespace pushgn::eval
