// The C API: status codes, messages, caller-owned output, agreement with the C++ API.
#include <gtest/gtest.h>

#include <span>

#include "pushgn/pushgn.h"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

// The C API's objects as a C++ scene.
Scene scene_of(std::span<const pushgn_object> objects) {
  Scene scene;
  for (const pushgn_object& o : objects) {
    Object x;
    std::copy(o.position, o.position + 3, x.position.begin());
    std::copy(o.rotation, o.rotation + 9, x.rotation.begin());
    std::copy(o.size, o.size + 3, x.size.begin());
    scene.objects.push_back(x);
  }
  return scene;
}

TEST(CApi, LoadPredictAndErrors) {
  const std::string path = testing::TempDir() + "/c_api.pgnw";
  const ModelParams params = ModelParams::random(test::small_architecture(16, 3), 2);
  write_weights(path, params);

  pushgn_model* model = nullptr;
  EXPECT_EQ(pushgn_model_load((path + ".missing").c_str(), &model), PUSHGN_ERROR_IO);
  EXPECT_EQ(model, nullptr);
  EXPECT_NE(std::string(pushgn_last_error()).find("cannot open"), std::string::npos);
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();

  pushgn_predictor* predictor = nullptr;
  ASSERT_EQ(pushgn_predictor_create(model, &predictor), PUSHGN_OK);
  pushgn_model_free(model);  // the predictor keeps the model alive

  pushgn_object objects[2] = {{{0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                              {{0.7, 0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}}};
  pushgn_push pushes[3] = {
      {{1, 0, 0}, {0.5, 0, 0.065}}, {{0, 1, 0}, {0.5, 0.02, 0.065}}, {{1, 1, 0}, {0.48, 0, 0.065}}};
  pushgn_object out[6];
  ASSERT_EQ(pushgn_predict(predictor, objects, 2, pushes, 3, out), PUSHGN_OK) << pushgn_last_error();

  // Same answer through the C++ API.
  Predictor cpp{Model(params)};
  const Scene scene = scene_of(objects);
  std::vector<Push> cpp_pushes;
  for (const auto& p : pushes)
    cpp_pushes.push_back(
        {{p.direction[0], p.direction[1], p.direction[2]}, {p.endpoint[0], p.endpoint[1], p.endpoint[2]}});
  std::vector<Scene> expect;
  cpp.predict(scene, cpp_pushes, expect);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(out[k * 2 + i].position[0], expect[k].objects[i].position[0]);
  }

  pushes[1].direction[2] = 0.5;  // not horizontal
  EXPECT_EQ(pushgn_predict(predictor, objects, 2, pushes, 3, out), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("horizontal"), std::string::npos);
  EXPECT_EQ(pushgn_predict(predictor, nullptr, 2, pushes, 3, out), PUSHGN_ERROR_INVALID_ARGUMENT);
  pushgn_predictor_free(predictor);
  pushgn_predictor_free(nullptr);
  pushgn_model_free(nullptr);
}

TEST(CApi, PredictorOptionsMatchTheCppOptions) {
  const ModelParams params = ModelParams::random(test::small_architecture(16, 3), 5);
  const std::string path = testing::TempDir() + "/c_api_options.pgnw";
  write_weights(path, params);
  pushgn_model* model = nullptr;
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();

  const pushgn_object objects[2] = {{{0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                                    {{0.62, 0.05, 0.04}, {0, -1, 0, 1, 0, 0, 0, 0, 1}, {0.08, 0.12, 0.08}}};
  const pushgn_push push = {{1, 0.3, 0}, {0.5, 0.01, 0.065}};
  const auto run = [&](const pushgn_predictor_options* options) {
    pushgn_predictor* p = nullptr;
    EXPECT_EQ(pushgn_predictor_create_with_options(model, options, &p), PUSHGN_OK) << pushgn_last_error();
    std::vector<pushgn_object> out(2);
    EXPECT_EQ(pushgn_predict(p, objects, 2, &push, 1, out.data()), PUSHGN_OK) << pushgn_last_error();
    pushgn_predictor_free(p);
    return out;
  };
  const std::vector<pushgn_object> defaults = run(nullptr);
  const pushgn_predictor_options one_thread = {1, PUSHGN_ISA_SCALAR, 0, 0, 0, 0};
  const std::vector<pushgn_object> scalar = run(&one_thread);
  const pushgn_predictor_options bf16 = {2, PUSHGN_ISA_AUTOMATIC, PUSHGN_PRECISION_BF16, 0, 0, 0};
  const std::vector<pushgn_object> low = run(&bf16);
  const pushgn_predictor_options int8 = {2, PUSHGN_ISA_AUTOMATIC, PUSHGN_PRECISION_INT8, 0, 0, 0};
  const std::vector<pushgn_object> quantised = run(&int8);
  const pushgn_predictor_options mirror = {1, PUSHGN_ISA_SCALAR, 0, 0, 1, 0};
  const std::vector<pushgn_object> averaged = run(&mirror);

  // The same options through the C++ API give the same bytes.
  PredictorOptions o;
  o.threads = 1;
  o.isa = Isa::scalar;
  Predictor cpp(Model(params), o);
  o.mirror_average = true;
  Predictor cpp_mirror(Model(params), o);
  const Scene scene = scene_of(objects);
  std::vector<Scene> expect, expect_mirror;
  cpp.predict(scene, std::vector<Push>{{{1, 0.3, 0}, {0.5, 0.01, 0.065}}}, expect);
  cpp_mirror.predict(scene, std::vector<Push>{{{1, 0.3, 0}, {0.5, 0.01, 0.065}}}, expect_mirror);
  for (int i = 0; i < 2; ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(scalar[i].position[c], expect[0].objects[i].position[c]);
      EXPECT_EQ(averaged[i].position[c], expect_mirror[0].objects[i].position[c]);
      EXPECT_NE(averaged[i].position[c], scalar[i].position[c]);
      EXPECT_NEAR(defaults[i].position[c], scalar[i].position[c], 1e-4);  // fp32 paths agree to rounding
      EXPECT_NEAR(low[i].position[c], scalar[i].position[c], 0.1);        // bf16: a coarser bound
      EXPECT_NEAR(quantised[i].position[c], scalar[i].position[c], 0.1);  // int8 likewise
      EXPECT_NE(quantised[i].position[c], low[i].position[c]);            // and another path than bf16's
    }
  }

  pushgn_predictor* p = nullptr;
  const pushgn_predictor_options negative = {-1, PUSHGN_ISA_AUTOMATIC, 0, 0, 0, 0};
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &negative, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("threads"), std::string::npos);
  const pushgn_predictor_options unknown = {0, 9, 0, 0, 0, 0};
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &unknown, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("unknown isa 9"), std::string::npos);
  const pushgn_predictor_options int4 = {0, PUSHGN_ISA_AUTOMATIC, 7, 0, 0, 0};
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &int4, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("unknown precision 7"), std::string::npos);
  const pushgn_predictor_options too_many = {0, PUSHGN_ISA_AUTOMATIC, 0, 257, 0, 0};
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &too_many, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("max_objects is 257"), std::string::npos);
  const pushgn_predictor_options maybe = {0, PUSHGN_ISA_AUTOMATIC, 0, 0, 2, 0};
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &maybe, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("mirror_average must be 0 or 1, got 2"), std::string::npos);
  EXPECT_EQ(p, nullptr);

  // 65 objects: refused by default (naming the limit) before anything is allocated, accepted
  // with max_objects = 65.
  std::vector<pushgn_object> crowd(65, objects[0]);
  for (std::size_t i = 0; i < crowd.size(); ++i) crowd[i].position[1] = 0.2 * static_cast<double>(i);
  std::vector<pushgn_object> after(crowd.size());
  const pushgn_push ahead = {{1, 0, 0}, {0.5, 0, 0.065}};
  ASSERT_EQ(pushgn_predictor_create(model, &p), PUSHGN_OK);
  EXPECT_EQ(pushgn_predict(p, crowd.data(), crowd.size(), &ahead, 1, after.data()), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("limit of 64"), std::string::npos) << pushgn_last_error();
  pushgn_predictor_free(p);
  const pushgn_predictor_options roomy = {1, PUSHGN_ISA_AUTOMATIC, 0, 65, 0, 0};
  ASSERT_EQ(pushgn_predictor_create_with_options(model, &roomy, &p), PUSHGN_OK);
  EXPECT_EQ(pushgn_predict(p, crowd.data(), crowd.size(), &ahead, 1, after.data()), PUSHGN_OK) << pushgn_last_error();
  pushgn_predictor_free(p);
  p = nullptr;
  EXPECT_EQ(pushgn_predictor_create_with_options(nullptr, nullptr, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  pushgn_model_free(model);
}

// A model recording 2-3 trained objects: the default predictor refuses 4 with the C++ message,
// allow_untrained_object_counts = 1 predicts them as C++ with the option does.
TEST(CApi, RefusesUntrainedObjectCountsUnlessAllowed) {
  ModelParams params = ModelParams::random(test::small_architecture(16, 2), 4);
  params.trained_objects = {2, 3};
  const std::string path = testing::TempDir() + "/c_api_counts.pgnw";
  write_weights(path, params);
  pushgn_model* model = nullptr;
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();
  std::vector<pushgn_object> four(4, {{0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  for (std::size_t i = 0; i < four.size(); ++i) four[i].position[1] = 0.2 * static_cast<double>(i);
  const pushgn_push push = {{1, 0, 0}, {0.52, 0, 0.065}};
  std::vector<pushgn_object> out(4);

  pushgn_predictor* p = nullptr;
  ASSERT_EQ(pushgn_predictor_create(model, &p), PUSHGN_OK);
  EXPECT_EQ(pushgn_predict(p, four.data(), 3, &push, 1, out.data()), PUSHGN_OK) << pushgn_last_error();
  EXPECT_EQ(pushgn_predict(p, four.data(), 4, &push, 1, out.data()), PUSHGN_ERROR_INVALID_ARGUMENT);
  const std::string e = pushgn_last_error();
  EXPECT_NE(e.find("has 4 objects"), std::string::npos) << e;
  EXPECT_NE(e.find("(2-3)"), std::string::npos) << e;
  EXPECT_NE(e.find("pushgn_predictor_options.allow_untrained_object_counts"), std::string::npos) << e;
  pushgn_predictor_free(p);

  const pushgn_predictor_options allow = {1, PUSHGN_ISA_AUTOMATIC, 0, 0, 0, 1};
  ASSERT_EQ(pushgn_predictor_create_with_options(model, &allow, &p), PUSHGN_OK) << pushgn_last_error();
  EXPECT_EQ(pushgn_predict(p, four.data(), 4, &push, 1, out.data()), PUSHGN_OK) << pushgn_last_error();
  pushgn_predictor_free(p);
  PredictorOptions o;
  o.threads = 1;
  o.allow_untrained_object_counts = true;
  Predictor cpp(Model::load(path), o);
  std::vector<Scene> expect;
  cpp.predict(scene_of(std::span<const pushgn_object>(four)), std::vector<Push>{{{1, 0, 0}, {0.52, 0, 0.065}}}, expect);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out[i].position[c], expect[0].objects[i].position[c]);

  const pushgn_predictor_options maybe = {1, PUSHGN_ISA_AUTOMATIC, 0, 0, 0, 2};
  p = nullptr;
  EXPECT_EQ(pushgn_predictor_create_with_options(model, &maybe, &p), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("allow_untrained_object_counts must be 0 or 1, got 2"),
            std::string::npos);
  EXPECT_EQ(p, nullptr);
  pushgn_model_free(model);
}

// pushgn_predictor_set_pusher: the C++ Predictor::set_pusher, with its errors as statuses.
TEST(CApi, SetPusherMatchesTheCppPusher) {
  const std::string path = testing::TempDir() + "/c_api_pusher.pgnw";
  Architecture a = test::small_architecture(16, 3);
  a.set_pusher_inputs(true);
  ModelParams params = ModelParams::random(a, 3);
  params.node_in.std[15] = params.node_in.std[16] = 0.01f;
  write_weights(path, params);
  pushgn_model* model = nullptr;
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();
  pushgn_predictor* predictor = nullptr;
  ASSERT_EQ(pushgn_predictor_create(model, &predictor), PUSHGN_OK);
  pushgn_model_free(model);
  EXPECT_EQ(pushgn_predictor_set_pusher(nullptr, 0.08, 0.03), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(pushgn_predictor_set_pusher(predictor, NAN, 0.03), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("width"), std::string::npos) << pushgn_last_error();
  EXPECT_EQ(pushgn_predictor_set_pusher(predictor, 0.08, 2.0), PUSHGN_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(pushgn_predictor_set_pusher(predictor, 0.06, 0.045), PUSHGN_OK) << pushgn_last_error();

  pushgn_object objects[2] = {{{0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                              {{0.7, 0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}}};
  pushgn_push push = {{1, 0, 0}, {0.5, 0, 0.065}};
  pushgn_object out[2];
  ASSERT_EQ(pushgn_predict(predictor, objects, 2, &push, 1, out), PUSHGN_OK) << pushgn_last_error();
  PredictorOptions o;
  o.pusher = {0.06, 0.045};
  Predictor cpp(Model(params), o);
  std::vector<Scene> expect;
  const Push p{{1, 0, 0}, {0.5, 0, 0.065}};
  cpp.predict(scene_of(objects), std::span(&p, 1), expect);
  for (int i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(out[i].position[0], expect[0].objects[i].position[0]);
  pushgn_predictor_free(predictor);
}

// pushgn_predict_solids: cylinders and material reach the model as through the C++ API; a box-only
// model refuses a cylinder, and a bad shape code or material is a named error.
TEST(CApi, SolidsCarryShapeAndMaterial) {
  const std::string path = testing::TempDir() + "/c_api_solids.pgnw";
  Architecture a = test::small_architecture(16, 3);
  a.set_shape_inputs(true);
  a.set_material_inputs(true);
  const ModelParams params = ModelParams::random(a, 4);
  write_weights(path, params);
  pushgn_model* model = nullptr;
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();
  pushgn_predictor* predictor = nullptr;
  ASSERT_EQ(pushgn_predictor_create(model, &predictor), PUSHGN_OK);
  pushgn_model_free(model);
  pushgn_solid objects[2] = {};
  objects[0].object = {{0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
  objects[0].mass = 0.8;
  objects[1].object = {{0.7, 0.1, 0.04}, {0, 0, 1, 0, 1, 0, -1, 0, 0}, {0.08, 0.08, 0.2}};  // lying
  objects[1].shape = PUSHGN_SHAPE_CYLINDER;
  objects[1].friction = 0.3;
  const pushgn_push push = {{1, 0, 0}, {0.5, 0, 0.065}};
  pushgn_solid out[2];
  ASSERT_EQ(pushgn_predict_solids(predictor, objects, 2, &push, 1, out), PUSHGN_OK) << pushgn_last_error();
  Scene scene;
  scene.objects = {{"", {0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                   {"", {0.7, 0.1, 0.04}, {0, 0, 1, 0, 1, 0, -1, 0, 0}, {0.08, 0.08, 0.2}, ShapeKind::cylinder}};
  scene.objects[0].mass = 0.8;
  scene.objects[1].friction = 0.3;
  Predictor cpp{Model(params)};
  std::vector<Scene> expect;
  const Push p{{1, 0, 0}, {0.5, 0, 0.065}};
  cpp.predict(scene, std::span(&p, 1), expect);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(out[i].object.rotation[k], expect[0].objects[i].rotation[k]);
    EXPECT_DOUBLE_EQ(out[i].object.position[0], expect[0].objects[i].position[0]);
  }
  EXPECT_EQ(out[1].shape, PUSHGN_SHAPE_CYLINDER);
  EXPECT_EQ(out[1].friction, 0.3);
  EXPECT_EQ(out[0].mass, 0.8);
  EXPECT_EQ(out[0].friction, 0.0);  // unknown stays unknown

  objects[1].shape = 7;
  EXPECT_EQ(pushgn_predict_solids(predictor, objects, 2, &push, 1, out), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("object 1: shape 7 is not a pushgn_shape"), std::string::npos)
      << pushgn_last_error();
  objects[1].shape = PUSHGN_SHAPE_CYLINDER;
  objects[1].friction = -1;
  EXPECT_EQ(pushgn_predict_solids(predictor, objects, 2, &push, 1, out), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("friction"), std::string::npos) << pushgn_last_error();
  pushgn_predictor_free(predictor);

  // A box-only model refuses the cylinder by name.
  write_weights(path, ModelParams::random(test::small_architecture(16, 3), 4));
  ASSERT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_OK) << pushgn_last_error();
  ASSERT_EQ(pushgn_predictor_create(model, &predictor), PUSHGN_OK);
  pushgn_model_free(model);
  objects[1].friction = 0.3;
  EXPECT_EQ(pushgn_predict_solids(predictor, objects, 2, &push, 1, out), PUSHGN_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(pushgn_last_error()).find("is a cylinder, and the model reads boxes only"), std::string::npos)
      << pushgn_last_error();
  pushgn_predictor_free(predictor);
}

TEST(CApi, CorruptFileIsAFormatError) {
  const std::string path = testing::TempDir() + "/corrupt.pgnw";
  std::vector<std::byte> bytes = serialize_weights(ModelParams::random(test::small_architecture(4, 1), 2));
  bytes[100] ^= std::byte{0xff};
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  pushgn_model* model = nullptr;
  EXPECT_EQ(pushgn_model_load(path.c_str(), &model), PUSHGN_ERROR_FORMAT);
  EXPECT_NE(std::string(pushgn_last_error()).find("checksum"), std::string::npos);
}

}  // namespace
}  // namespace pushgn
