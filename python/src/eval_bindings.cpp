// pushgn.read_dataset and pushgn.eval: recorded pushes as NumPy arrays, and `pushgn eval --json`
// as a dict, over the tools' dataset reader and evaluation.
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "arrays.hpp"
#include "options.hpp"
#include "trainer/evaluate.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace pushgn::python {

namespace {

// Iterates the pushes of a dataset: one dict per push, or per batch of up to `batch` pushes.
class DatasetIterator {
 public:
  DatasetIterator(const std::string& path, const std::string& split, int batch, bool allow_unfinished,
                  const std::optional<Pusher>& pusher)
      : batch_(batch) {
    eval::EvalRequest request;  // checks the split's name and the pusher the way `pushgn eval` does
    request.split = split;
    request.pusher = pusher;
    eval::check_request(request);
    if (batch < 0) throw py::value_error("batch: expected >= 0 (0: one push at a time), got " + std::to_string(batch));
    source_ = std::make_unique<eval::PushSource>(
        path, eval::parse_split_option(split),
        allow_unfinished ? data::OpenMode::allow_unfinished : data::OpenMode::finished_only);
    // Each push's pusher where it is known (docs/json-formats.md, "The pusher of a push"): a model
    // with pusher inputs must be told the pusher each push was made with.
    pushers_.emplace(source_->metadata_json(), path, pusher, "pusher");
  }

  py::object next() {
    if (batch_ == 0) {
      Read r;
      if (!read(r)) throw py::stop_iteration();
      return push_dict(r);
    }
    std::vector<Read> records;
    for (Read r; static_cast<int>(records.size()) < batch_ && read(r);) records.push_back(std::move(r));
    if (records.empty()) throw py::stop_iteration();
    return batch_dict(records);
  }

  const std::string& metadata() const { return source_->metadata_json(); }
  bool finished() const { return source_->finished(); }

 private:
  // A record and its pusher, where known.
  struct Read {
    PushRecord record;
    std::optional<Pusher> pusher;
  };

  bool read(Read& r) {
    py::gil_scoped_release release;
    if (!source_->next(r.record)) return false;
    r.pusher = pushers_->find(r.record, source_->line());
    return true;
  }

  static py::dict push_dict(const Read& read) {
    const PushRecord& r = read.record;
    py::dict d;
    if (read.pusher) d["pusher"] = py::make_tuple(read.pusher->width, read.pusher->depth);
    d["scene"] = r.scene_id;
    d["positions"] = positions_of(r.before);
    d["rotations"] = rotations_of(r.before);
    d["sizes"] = sizes_of(r.before);
    d["direction"] = Array(3, r.push.direction.data());
    d["endpoint"] = Array(3, r.push.endpoint.data());
    d["positions_after"] = positions_of(r.after);
    d["rotations_after"] = rotations_of(r.after);
    d["before"] = r.before;
    d["after"] = r.after;
    return d;
  }

  static py::dict batch_dict(const std::vector<Read>& records) {
    const py::ssize_t b = static_cast<py::ssize_t>(records.size());
    Array directions({b, py::ssize_t{3}}), endpoints({b, py::ssize_t{3}});
    auto dir = directions.mutable_unchecked<2>();
    auto end = endpoints.mutable_unchecked<2>();
    std::vector<long long> ids;
    std::vector<Scene> before, after;
    bool all_pushers = true;
    for (py::ssize_t i = 0; i < b; ++i) {
      const PushRecord& r = records[static_cast<std::size_t>(i)].record;
      for (int k = 0; k < 3; ++k) dir(i, k) = r.push.direction[k], end(i, k) = r.push.endpoint[k];
      ids.push_back(r.scene_id);
      before.push_back(r.before);
      after.push_back(r.after);
      all_pushers = all_pushers && records[static_cast<std::size_t>(i)].pusher;
    }
    py::dict d;
    if (all_pushers) {  // predict_scenes takes a pusher for every push or for none
      Array sizes({b, py::ssize_t{2}});
      auto w = sizes.mutable_unchecked<2>();
      for (py::ssize_t i = 0; i < b; ++i) {
        const Pusher& p = *records[static_cast<std::size_t>(i)].pusher;
        w(i, 0) = p.width, w(i, 1) = p.depth;
      }
      d["pushers"] = sizes;
    }
    d["scenes"] = ids;
    d["before"] = before;
    d["directions"] = directions;
    d["endpoints"] = endpoints;
    d["after"] = after;
    return d;
  }

  int batch_;
  std::unique_ptr<eval::PushSource> source_;
  std::optional<eval::ScenePushers> pushers_;  // made once the source is open
};

// `pushgn eval --json`'s object as a Python dict (parsed from the same JSON text).
py::object evaluate_to_dict(Predictor& predictor, const eval::EvalRequest& request, const std::string& weights) {
  std::string text;
  {
    py::gil_scoped_release release;
    nlohmann::json j = eval::result_json(eval::evaluate(predictor, request), request);
    if (!weights.empty()) j["weights"] = weights;
    text = j.dump();
  }
  return py::module_::import("json").attr("loads")(text);
}

// The pusher= argument: (width, depth) in metres, or None.
using PusherArg = std::optional<std::pair<double, double>>;

std::optional<Pusher> pusher_of(const PusherArg& pusher) {
  if (!pusher) return std::nullopt;
  return Pusher{pusher->first, pusher->second};
}

eval::EvalRequest request_of(const std::string& data, const std::string& split, const std::string& boxes,
                             bool allow_unfinished, const PusherArg& pusher, bool hide_material) {
  eval::EvalRequest r;
  r.hide_material = hide_material;
  r.data = data;
  r.split = split;
  r.boxes = boxes;
  r.allow_unfinished = allow_unfinished;
  r.pusher = pusher_of(pusher);
  r.pusher_option = "pusher";
  return r;
}

}  // namespace

void bind_eval(py::module_& m) {
  py::class_<DatasetIterator>(m, "DatasetIterator", "The pushes of a dataset, in file order (see read_dataset).")
      .def("__iter__", [](DatasetIterator& it) -> DatasetIterator& { return it; })
      .def("__next__", &DatasetIterator::next)
      .def_property_readonly("metadata", &DatasetIterator::metadata, "The dataset's metadata (JSON text).")
      .def_property_readonly("finished", &DatasetIterator::finished, "False while the dataset is still written.");
  m.def(
      "read_dataset",
      [](const std::string& path, const std::string& split, int batch, bool allow_unfinished, const PusherArg& pusher) {
        return DatasetIterator(path, split, batch, allow_unfinished, pusher_of(pusher));
      },
      py::arg("path"), py::arg("split") = "all", py::arg("batch") = 0, py::arg("allow_unfinished") = false,
      py::arg("pusher") = py::none(),
      "Recorded pushes of a .pgnd or .jsonl file: a dict of arrays per push (batch 0) or per batch. pusher: "
      "(width, depth) in metres for records without their own (docs/json-formats.md).");
  m.def(
      "eval",
      [](const Model& model, const std::string& data, const std::string& split, const std::string& boxes,
         bool allow_unfinished, int threads, const std::string& precision, bool mirror_average, const PusherArg& pusher,
         bool allow_untrained_object_counts, bool hide_material) {
        PredictorOptions o = predictor_options(threads, "automatic", precision, PredictorOptions{}.max_objects);
        o.mirror_average = mirror_average;
        o.allow_untrained_object_counts = allow_untrained_object_counts;
        Predictor predictor(model, o);
        return evaluate_to_dict(predictor, request_of(data, split, boxes, allow_unfinished, pusher, hide_material), "");
      },
      py::arg("model"), py::arg("data"), py::arg("split") = "all", py::arg("boxes") = "all",
      py::arg("allow_unfinished") = false, py::arg("threads") = 0, py::arg("precision") = "fp32",
      py::arg("mirror_average") = false, py::arg("pusher") = py::none(),
      py::arg("allow_untrained_object_counts") = false, py::arg("hide_material") = false,
      "Prediction accuracy on recorded pushes: the figures of `pushgn eval --json`, as a dict. pusher: "
      "(width, depth) in metres for records without their own, as `pushgn eval --pusher W,D`; hide_material: "
      "tell the model no object's friction or mass, as `pushgn eval --hide-material`.");
  m.def(
      "eval",
      [](const std::string& weights, const std::string& data, const std::string& split, const std::string& boxes,
         bool allow_unfinished, int threads, const std::string& precision, bool mirror_average, const PusherArg& pusher,
         bool allow_untrained_object_counts, bool hide_material) {
        PredictorOptions o = predictor_options(threads, "automatic", precision, PredictorOptions{}.max_objects);
        o.mirror_average = mirror_average;
        o.allow_untrained_object_counts = allow_untrained_object_counts;
        Predictor predictor(Model::load(weights), o);
        return evaluate_to_dict(predictor, request_of(data, split, boxes, allow_unfinished, pusher, hide_material),
                                weights);
      },
      py::arg("weights"), py::arg("data"), py::arg("split") = "all", py::arg("boxes") = "all",
      py::arg("allow_unfinished") = false, py::arg("threads") = 0, py::arg("precision") = "fp32",
      py::arg("mirror_average") = false, py::arg("pusher") = py::none(),
      py::arg("allow_untrained_object_counts") = false, py::arg("hide_material") = false,
      "The same with a weight file's path (kept as the dict's \"weights\", as the command line does).");
}

}  // namespace pushgn::python
