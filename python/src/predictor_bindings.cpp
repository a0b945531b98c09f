// pushgn.Model and pushgn.Predictor: batch prediction on arrays, the GIL released inside.
#include <pybind11/stl.h>

#include <optional>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "options.hpp"

namespace pushgn::python {

namespace {

py::dict architecture_dict(const Architecture& a) {
  py::dict d;
  d["node_latent"] = a.node_latent;
  d["edge_latent"] = a.edge_latent;
  d["global_latent"] = a.global_latent;
  d["steps"] = a.steps;
  d["box_frames"] = a.box_frames == BoxFrames::canonical ? "canonical" : "given";
  d["pusher_inputs"] = a.pusher_inputs;
  d["shape_inputs"] = a.shape_inputs;
  d["material_inputs"] = a.material_inputs;
  d["edge_radius"] = a.edge_radius_mm / 1000.0;  // metres; 0: complete graphs
  d["aggregation"] = aggregation_name(a.aggregation);
  return d;
}

// (B,N,3) positions and (B,N,3,3) rotations of predicted scenes of N objects each.
py::tuple scenes_to_arrays(const std::vector<Scene>& scenes, py::ssize_t n) {
  const py::ssize_t b = static_cast<py::ssize_t>(scenes.size());
  Array pos({b, n, py::ssize_t{3}}), rot({b, n, py::ssize_t{3}, py::ssize_t{3}});
  auto p = pos.mutable_unchecked<3>();
  auto r = rot.mutable_unchecked<4>();
  for (py::ssize_t i = 0; i < b; ++i) {
    for (py::ssize_t j = 0; j < n; ++j) {
      const Object& o = scenes[static_cast<std::size_t>(i)].objects[static_cast<std::size_t>(j)];
      for (int k = 0; k < 3; ++k) p(i, j, k) = o.position[k];
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) r(i, j, x, y) = o.rotation[3 * x + y];
    }
  }
  return py::make_tuple(pos, rot);
}

}  // namespace

void bind_predictor(py::module_& m) {
  py::class_<Model>(m, "Model", "A loaded, immutable model; share one between predictors and planners.")
      .def_static("load", &Model::load, py::arg("path"), "Loads a .pgnw weight file.")
      .def_property_readonly(
          "parameter_count", [](const Model& mo) { return mo.architecture().parameter_count(); },
          "Learnable parameters (weights and biases).")
      .def_property_readonly(
          "architecture", [](const Model& mo) { return architecture_dict(mo.architecture()); },
          "Latent sizes, core steps and box-frame convention, as a dict.")
      .def_property_readonly("metadata", &Model::metadata_json, "The weight file's metadata (JSON text).")
      .def_property_readonly(
          "trained_objects",
          [](const Model& mo) -> py::object {
            const ObjectCounts& c = mo.trained_objects();
            if (!c.known()) return py::none();
            return py::make_tuple(c.min, c.max);
          },
          "(min, max) objects per scene the model was trained on, or None when unknown; predictors refuse other "
          "counts unless allow_untrained_object_counts.")
      .def_property_readonly(
          "trained_objects_source",
          [](const Model& mo) {
            switch (mo.trained_objects_source()) {
              case TrainedObjectsSource::descriptor:
                return "descriptor";
              case TrainedObjectsSource::metadata:
                return "metadata";
              default:
                return "unknown";
            }
          },
          "Where trained_objects comes from: \"descriptor\" (recorded), \"metadata\" (an older file's) or "
          "\"unknown\".");

  py::class_<Predictor>(m, "Predictor", "Runs a model; one per thread (its workspace is reused between calls).")
      .def(py::init([](const Model& model, int threads, const std::string& isa, const std::string& precision,
                       int max_objects, std::pair<double, double> pusher, bool mirror_average,
                       bool allow_untrained_object_counts) {
             PredictorOptions o = predictor_options(threads, isa, precision, max_objects);
             o.pusher = {pusher.first, pusher.second};
             o.mirror_average = mirror_average;
             o.allow_untrained_object_counts = allow_untrained_object_counts;
             return Predictor(model, o);
           }),
           py::arg("model"), py::arg("threads") = 0, py::arg("isa") = "automatic", py::arg("precision") = "fp32",
           py::arg("max_objects") = 64, py::arg("pusher") = std::pair<double, double>{0.08, 0.03},
           py::arg("mirror_average") = false, py::arg("allow_untrained_object_counts") = false,
           "threads 0: the process-wide pool of all cores; 1: the calling thread only. pusher: (width, depth) in "
           "metres, read by models with pusher inputs. mirror_average: also predict each push's mirror image and "
           "average the two (more accurate, twice the cost). allow_untrained_object_counts: predict scenes whose "
           "object count lies outside Model.trained_objects (default: pushgn.Error).")
      .def(
          "predict",
          [](Predictor& p, const Array& positions, const Array& rotations, const Array& sizes, const Array& directions,
             const Array& endpoints) {
            const Scene scene = scene_from_arrays(positions, rotations, sizes, {});
            const std::vector<Push> pushes = pushes_from_arrays(directions, endpoints);
            std::vector<Scene> out;
            {
              py::gil_scoped_release release;
              p.predict(scene, pushes, out);
            }
            return scenes_to_arrays(out, static_cast<py::ssize_t>(scene.objects.size()));
          },
          py::arg("positions"), py::arg("rotations"), py::arg("sizes"), py::arg("directions"), py::arg("endpoints"),
          "Each of B pushes applied to one scene of N boxes: (positions (B,N,3), rotations (B,N,3,3)).")
      .def(
          "predict_scenes",
          [](Predictor& p, const std::vector<Scene>& scenes, const Array& directions, const Array& endpoints,
             const std::optional<Array>& pushers) {
            const std::vector<Push> pushes = pushes_from_arrays(directions, endpoints);
            if (pushes.size() != scenes.size()) {
              throw py::value_error("predict_scenes: " + std::to_string(scenes.size()) + " scenes but " +
                                    std::to_string(pushes.size()) + " pushes");
            }
            std::vector<Pusher> sizes;
            if (pushers) {
              expect_shape(*pushers, {directions.shape(0), 2}, "pushers");
              for (py::ssize_t i = 0; i < pushers->shape(0); ++i)
                sizes.push_back({pushers->at(i, 0), pushers->at(i, 1)});
            }
            std::vector<Scene> out;
            {
              py::gil_scoped_release release;
              p.predict(scenes, pushes, sizes, out);
            }
            return out;
          },
          py::arg("scenes"), py::arg("directions"), py::arg("endpoints"), py::arg("pushers") = py::none(),
          "Push i applied to scenes[i] (any object counts): the list of scenes after. pushers: (B,2) "
          "width and depth of push i's pusher (read_dataset's batch['pushers']), read by models with pusher "
          "inputs; None: the predictor's pusher for all.")
      .def_property_readonly(
          "threads", [](const Predictor& p) { return p.options().threads; }, "Threads in use.")
      .def_property_readonly(
          "isa", [](const Predictor& p) { return std::string(isa_name(p.options().isa)); }, "Instruction set in use.");
}

}  // namespace pushgn::python
