// The C API: C++ exceptions become status codes plus a thread-local message (c_status.hpp).
#include <cstring>
#include <fstream>
#include <string>
#include <utility>

#include "api/c_handles.hpp"
#include "api/c_options.hpp"
#include "api/c_status.hpp"
#include "pushgn/model.hpp"
#include "pushgn/pushgn.h"

struct PUSHGN_HANDLE pushgn_predictor {
  pushgn::Predictor predictor;
  std::vector<pushgn::Push> pushes;
  std::vector<pushgn::Scene> out;
  pushgn::Scene scene;
};

namespace {

using pushgn::detail::fail;
using pushgn::detail::guarded;

}  // namespace

extern "C" {

pushgn_status pushgn_model_load(const char* path, pushgn_model** out) {
  if (out == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_model_load: out is NULL");
  *out = nullptr;
  if (path == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_model_load: path is NULL");
  if (!std::ifstream(path, std::ios::binary))
    return fail(PUSHGN_ERROR_IO, std::string(path) + ": cannot open weight file");
  return guarded(PUSHGN_ERROR_FORMAT, [&] { *out = new pushgn_model{pushgn::Model::load(path)}; });
}

void pushgn_model_free(pushgn_model* model) { delete model; }

pushgn_status pushgn_predictor_create(const pushgn_model* model, pushgn_predictor** out) {
  if (out == nullptr || model == nullptr)
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_predictor_create: NULL argument");
  *out = nullptr;
  return guarded(PUSHGN_ERROR_INTERNAL, [&] {
    *out = new pushgn_predictor{pushgn::Predictor(model->model), {}, {}, {}};
  });
}

pushgn_status pushgn_predictor_create_with_options(const pushgn_model* model, const pushgn_predictor_options* options,
                                                   pushgn_predictor** out) {
  if (out == nullptr || model == nullptr) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_predictor_create_with_options: NULL argument");
  }
  *out = nullptr;
  if (options == nullptr) return pushgn_predictor_create(model, out);
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] {
    const pushgn::PredictorOptions o =
        pushgn::detail::predictor_options_from_c(*options, "pushgn_predictor_create_with_options");
    *out = new pushgn_predictor{pushgn::Predictor(model->model, o), {}, {}, {}};
  });
}

void pushgn_predictor_free(pushgn_predictor* predictor) { delete predictor; }

pushgn_status pushgn_predictor_set_pusher(pushgn_predictor* p, double width, double depth) {
  if (p == nullptr) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, "pushgn_predictor_set_pusher: NULL predictor");
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] { p->predictor.set_pusher({width, depth}); });
}

}  // extern "C"

namespace {

// Copies a C object's pose and size into `o` and back.
void from_c(const pushgn_object& c, pushgn::Object& o) {
  std::memcpy(o.position.data(), c.position, sizeof c.position);
  std::memcpy(o.rotation.data(), c.rotation, sizeof c.rotation);
  std::memcpy(o.size.data(), c.size, sizeof c.size);
}
void to_c(const pushgn::Object& o, pushgn_object& c) {
  std::memcpy(c.position, o.position.data(), sizeof c.position);
  std::memcpy(c.rotation, o.rotation.data(), sizeof c.rotation);
  std::memcpy(c.size, o.size.data(), sizeof c.size);
}

void from_c(const pushgn_solid& c, pushgn::Object& o) {
  from_c(c.object, o);
  if (c.shape < 0 || c.shape > static_cast<int>(pushgn::kLastShapeKind))
    throw pushgn::Error("shape " + std::to_string(c.shape) + " is not a pushgn_shape");
  o.shape = static_cast<pushgn::ShapeKind>(c.shape);
  o.friction.reset();
  o.mass.reset();
  if (c.friction != 0) o.friction = c.friction;  // validated with the object
  if (c.mass != 0) o.mass = c.mass;
}
void to_c(const pushgn::Object& o, pushgn_solid& c) {
  to_c(o, c.object);
  c.shape = static_cast<int>(o.shape);
  c.friction = o.friction.value_or(0.0);
  c.mass = o.mass.value_or(0.0);
}

// pushgn_predict for either object struct.
template <class CObject>
pushgn_status predict_c(pushgn_predictor* p, const CObject* objects, size_t n_objects, const pushgn_push* pushes,
                        size_t n_pushes, CObject* out, const char* what) {
  if (p == nullptr || objects == nullptr || pushes == nullptr || out == nullptr) {
    return fail(PUSHGN_ERROR_INVALID_ARGUMENT, std::string(what) + ": NULL argument");
  }
  if (n_objects == 0) return fail(PUSHGN_ERROR_INVALID_ARGUMENT, std::string(what) + ": no objects");
  return guarded(PUSHGN_ERROR_INVALID_ARGUMENT, [&] {
    p->scene.objects.resize(n_objects);
    for (size_t i = 0; i < n_objects; ++i) {
      try {
        from_c(objects[i], p->scene.objects[i]);
      } catch (const pushgn::Error& e) {
        throw pushgn::Error(std::string(what) + ": object " + std::to_string(i) + ": " + e.what());
      }
    }
    p->pushes.resize(n_pushes);
    for (size_t k = 0; k < n_pushes; ++k) {
      std::memcpy(p->pushes[k].direction.data(), pushes[k].direction, sizeof pushes[k].direction);
      std::memcpy(p->pushes[k].endpoint.data(), pushes[k].endpoint, sizeof pushes[k].endpoint);
    }
    p->predictor.predict(p->scene, p->pushes, p->out);
    for (size_t k = 0; k < n_pushes; ++k) {
      for (size_t i = 0; i < n_objects; ++i) to_c(p->out[k].objects[i], out[k * n_objects + i]);
    }
  });
}

}  // namespace

extern "C" {

pushgn_status pushgn_predict(pushgn_predictor* p, const pushgn_object* objects, size_t n_objects,
                             const pushgn_push* pushes, size_t n_pushes, pushgn_object* out) {
  return predict_c(p, objects, n_objects, pushes, n_pushes, out, "pushgn_predict");
}

pushgn_status pushgn_predict_solids(pushgn_predictor* p, const pushgn_solid* objects, size_t n_objects,
                                    const pushgn_push* pushes, size_t n_pushes, pushgn_solid* out) {
  return predict_c(p, objects, n_objects, pushes, n_pushes, out, "pushgn_predict_solids");
}

const char* pushgn_last_error(void) { return pushgn::detail::c_last_error().c_str(); }

}  // extern "C"

std::string& pushgn::bridge::c_last_error() {
  thread_local std::string message;
  return message;
}
