// Table III statistics on hand-checkable pushes, and `pushgn eval` end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "cli_runner.hpp"
#include "dataset/dataset.hpp"
#include "pushgn/pushgn.hpp"
#include "trainer/accuracy.hpp"
#include "trainer/synthetic_pushes.hpp"

namespace pushgn::eval {
namespace {

namespace fs = std::filesystem;

Object box(double x, double yaw_deg) {
  const double a = yaw_deg * M_PI / 180;
  Object o;
  o.position = {x, 0, 0.05};
  o.rotation = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  o.size = {0.1, 0.1, 0.1};
  return o;
}

TEST(Accuracy, HandCheckedPush) {
  // Object 0 truly moves 4 cm and turns 30 deg; the prediction is 1 cm short and 10 deg short.
  // Object 1 stays; the prediction moves it 2 cm and turns it 6 deg.
  const Scene before{{box(0.0, 0), box(0.5, 0)}};
  const Scene truth{{box(0.04, 30), box(0.5, 0)}};
  const Scene predicted{{box(0.03, 20), box(0.52, 6)}};
  AccuracyTable t;
  t.add(before, truth, predicted);
  EXPECT_EQ(t.pushes(), 1);
  EXPECT_NEAR(t.all().position_cm.mean(), 1.5, 1e-9);
  EXPECT_NEAR(t.all().position_cm.std(), 0.5, 1e-9);
  EXPECT_NEAR(t.all().orientation_deg.mean(), 8.0, 1e-6);
  EXPECT_NEAR(t.all().baseline_position_cm.mean(), 2.0, 1e-9);
  EXPECT_NEAR(t.all().baseline_orientation_deg.mean(), 15.0, 1e-6);
  EXPECT_EQ(t.moved().position_cm.count(), 1);
  EXPECT_NEAR(t.moved().position_cm.mean(), 1.0, 1e-9);
  EXPECT_NEAR(t.moved().orientation_deg.mean(), 10.0, 1e-6);
  const nlohmann::json j = t.to_json();
  EXPECT_EQ(j["pushes"], 1);
  EXPECT_NEAR(j["relative_to_mean_change"]["position"].get<double>(), 0.75, 1e-9);
  EXPECT_NEAR(j["baseline_no_change"]["orientation_error_deg"]["mean"].get<double>(), 15.0, 1e-6);
  EXPECT_EQ(j["per_object_count"]["2"]["pushes"], 1);
  EXPECT_EQ(j["moved_over_1cm"]["objects"], 1);
}

TEST(Accuracy, RejectsMismatchedObjectCounts) {
  AccuracyTable t;
  EXPECT_THROW(t.add(Scene{{box(0, 0)}}, Scene{{box(0, 0), box(1, 0)}}, Scene{{box(0, 0)}}), Error);
}

using pushgn::test::CliResult;
using pushgn::test::run_cli;

struct EvalCli : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("pushgn_eval_" + std::to_string(::getpid()));
  std::vector<PushRecord> records = test::synthetic_pushes(60, 5, 9);
  ModelParams params = ModelParams::random(test_architecture(), 4);
  void SetUp() override {
    fs::create_directories(dir);
    test::write_jsonl((dir / "p.jsonl").string(), records);
    test::write_jsonl((dir / "noscene.jsonl").string(), records, false);
    write_weights((dir / "w.pgnw").string(), params);
  }
  void TearDown() override { fs::remove_all(dir); }
  static Architecture test_architecture() {
    Architecture a = Architecture::paper();
    a.steps = 2;
    return a;
  }
};

// With and without --mirror-average (PredictorOptions::mirror_average).
TEST_F(EvalCli, JsonMatchesAnIndependentComputation) {
  for (const bool mirror : {false, true}) {
    SCOPED_TRACE(mirror ? "mirror-averaged" : "plain");
    const CliResult r =
        run_cli("eval --weights " + (dir / "w.pgnw").string() + " --data " + (dir / "p.jsonl").string() +
                " --split test --json" + (mirror ? " --mirror-average" : ""));
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mirror_average"], mirror);

    // The same figures computed here from the runtime's Predictor.
    PredictorOptions options;
    options.mirror_average = mirror;
    Predictor predictor{Model(params), options};
    RunningStats pos, base;
    long long pushes = 0;
    std::vector<Scene> after;
    for (const PushRecord& rec : records) {
      if (data::split_of_scene(static_cast<std::uint64_t>(rec.scene_id)) != data::Split::test) continue;
      ++pushes;
      predictor.predict(rec.before, std::span(&rec.push, 1), after);
      for (std::size_t i = 0; i < rec.before.objects.size(); ++i) {
        const Vec3 &p = after[0].objects[i].position, &t = rec.after.objects[i].position,
                   &b = rec.before.objects[i].position;
        pos.add(100 * std::hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]));
        base.add(100 * std::hypot(b[0] - t[0], b[1] - t[1], b[2] - t[2]));
      }
    }
    ASSERT_GT(pushes, 0);
    EXPECT_EQ(j["pushes"], pushes);
    EXPECT_NEAR(j["position_error_cm"]["mean"].get<double>(), pos.mean(), 1e-6);
    EXPECT_NEAR(j["position_error_cm"]["std"].get<double>(), pos.std(), 1e-6);
    EXPECT_NEAR(j["baseline_no_change"]["position_error_cm"]["mean"].get<double>(), base.mean(), 1e-9);
    EXPECT_TRUE(j["orientation_error_deg"].contains("mean"));
    EXPECT_TRUE(j["baseline_no_change"]["orientation_error_deg"].contains("std"));
  }
}

// A model recording fewer objects than the data holds: eval refuses (naming the flag) unless
// --allow-untrained-object-counts, which evaluates every push.
TEST_F(EvalCli, UntrainedObjectCountsNeedTheFlag) {
  ModelParams recorded = params;
  recorded.trained_objects = {1, 2};
  const std::string w = (dir / "w12.pgnw").string(), data = (dir / "p.jsonl").string();
  write_weights(w, recorded);
  std::size_t most = 0;
  for (const PushRecord& rec : records) most = std::max(most, rec.before.objects.size());
  ASSERT_GT(most, 2u);
  CliResult r = run_cli("eval --weights " + w + " --data " + data);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("outside the object counts the model was trained on (1-2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--allow-untrained-object-counts"), std::string::npos) << r.out;
  r = run_cli("eval --json --weights " + w + " --data " + data + " --allow-untrained-object-counts", false);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["pushes"], static_cast<long long>(records.size()));
}

TEST_F(EvalCli, PrintsTableForAllPushes) {
  const CliResult r =
      run_cli("eval --weights " + (dir / "w.pgnw").string() + " --data " + (dir / "noscene.jsonl").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("pushes: " + std::to_string(records.size())), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("moved > 1 cm"), std::string::npos);
  EXPECT_NE(r.out.find("relative to change"), std::string::npos);
}

TEST_F(EvalCli, ClearErrors) {
  const std::string w = " --weights " + (dir / "w.pgnw").string();
  CliResult r = run_cli("eval" + w + " --data " + (dir / "noscene.jsonl").string() + " --split test");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("\"scene\""), std::string::npos) << r.out;
  r = run_cli("eval" + w + " --data " + (dir / "p.jsonl").string() + " --split tset");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--split"), std::string::npos) << r.out;
  r = run_cli("eval" + w + " --data " + (dir / "missing.pgnd").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("missing.pgnd"), std::string::npos) << r.out;
}

TEST_F(EvalCli, BoxesSelectsPushesWithABoxOnAnotherFace) {
  // Every third push: its first box lies on its side (own y axis down) before and after.
  std::vector<PushRecord> mixed = records;
  long long off_base = 0;
  for (std::size_t k = 0; k < mixed.size(); k += 3) {
    for (Scene* s : {&mixed[k].before, &mixed[k].after}) s->objects[0].rotation = {1, 0, 0, 0, 0, -1, 0, 1, 0};
    ++off_base;
  }
  test::write_jsonl((dir / "mixed.jsonl").string(), mixed);
  const std::string cmd =
      "eval --json --weights " + (dir / "w.pgnw").string() + " --data " + (dir / "mixed.jsonl").string();
  auto pushes = [&](const std::string& boxes) {
    const CliResult r = run_cli(cmd + " --boxes " + boxes);
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(r.out)["pushes"].get<long long>();
  };
  EXPECT_EQ(pushes("off-base"), off_base);
  EXPECT_EQ(pushes("base"), static_cast<long long>(mixed.size()) - off_base);
  EXPECT_EQ(pushes("all"), static_cast<long long>(mixed.size()));
  const CliResult bad = run_cli(cmd + " --boxes sideways");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--boxes"), std::string::npos) << bad.out;
}

// `pushgn eval --pusher W,D` fills in the records without their own pusher (docs/json-formats.md,
// "The pusher of a push"): the figures equal a computation here with the runtime's Predictor told
// each push's pusher, the record's where it has one.
TEST_F(EvalCli, PusherOptionFillsInRecordsWithoutTheirOwn) {
  Architecture told = test_architecture();
  told.set_pusher_inputs(true);
  const ModelParams told_params = ModelParams::random(told, 5);
  write_weights((dir / "told.pgnw").string(), told_params);
  std::vector<PushRecord> mixed = records;
  for (std::size_t k = 0; k < mixed.size(); k += 3) mixed[k].pusher = Pusher{0.1, 0.05};
  test::write_jsonl((dir / "mixed.jsonl").string(), mixed);
  const std::string cmd =
      "eval --json --weights " + (dir / "told.pgnw").string() + " --data " + (dir / "mixed.jsonl").string();

  const CliResult r = run_cli(cmd + " --pusher 0.06,0.02", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pusher"], (nlohmann::json{{"width", 0.06}, {"depth", 0.02}}));
  Predictor predictor{Model(told_params)};
  RunningStats pos;
  std::vector<Scene> after;
  for (const PushRecord& rec : mixed) {
    const Pusher pusher = rec.pusher ? *rec.pusher : Pusher{0.06, 0.02};
    predictor.predict(std::span(&rec.before, 1), std::span(&rec.push, 1), std::span(&pusher, 1), after);
    for (std::size_t i = 0; i < rec.before.objects.size(); ++i) {
      const Vec3 &p = after[0].objects[i].position, &t = rec.after.objects[i].position;
      pos.add(100 * std::hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]));
    }
  }
  EXPECT_EQ(j["pushes"], static_cast<long long>(mixed.size()));
  EXPECT_NEAR(j["position_error_cm"]["mean"].get<double>(), pos.mean(), 1e-6);
  // Another option moves only the records without their own pusher: the figures change.
  const CliResult other = run_cli(cmd + " --pusher 0.09,0.04", false);
  ASSERT_EQ(other.code, 0) << other.out;
  EXPECT_NE(nlohmann::json::parse(other.out)["position_error_cm"]["mean"].get<double>(), pos.mean());

  // Without the option the first record with no pusher (line 2) is a named error; a model without
  // pusher inputs needs none; bad values are usage errors naming the option.
  CliResult bad = run_cli(cmd);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("mixed.jsonl:2: the pusher of this push is unknown"), std::string::npos) << bad.out;
  EXPECT_EQ(run_cli("eval --weights " + (dir / "w.pgnw").string() + " --data " + (dir / "mixed.jsonl").string()).code,
            0);
  for (const auto& [value, message] :
       {std::pair{"-0.08,0.03", "--pusher width must be in [0.001, 1] m, got -0.08"},
        std::pair{"0.08,nan", "--pusher depth must be in [0.001, 1] m, got nan"},
        std::pair{"0.08,2", "--pusher depth must be in [0.001, 1] m, got 2"},
        std::pair{"0.08", "--pusher expects W,D in metres"}, std::pair{"0.08,0.03,1", "--pusher expects W,D in metres"},
        std::pair{"wide,deep", "--pusher expects W,D in metres"}}) {
    bad = run_cli(cmd + " --pusher " + value);
    EXPECT_EQ(bad.code, 2) << value << ": " << bad.out;
    EXPECT_NE(bad.out.find(message), std::string::npos) << value << ": " << bad.out;
  }
}

// Every number of two `eval --json` objects within `rel` of each other; other values equal; the
// "data" keys (the file names) aside.
void expect_same_figures(const nlohmann::json& a, const nlohmann::json& b, const std::string& path = "") {
  if (a.is_number() && b.is_number() && !(a.is_number_integer() && b.is_number_integer())) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), 1e-9 * std::max(std::abs(x), std::abs(y))) << path << ": " << x << " vs " << y;
    return;
  }
  if (!a.is_object() || !b.is_object()) {
    EXPECT_EQ(a, b) << path;
    return;
  }
  for (const auto& [key, value] : a.items()) {
    if (key == "data") continue;
    ASSERT_TRUE(b.contains(key)) << path << "." << key;
    expect_same_figures(value, b[key], path + "." + key);
  }
  for (const auto& [key, value] : b.items()) EXPECT_TRUE(a.contains(key)) << path << "." << key;
}

// A dataset converted to JSON Lines (`pushgn convert`, which writes each record's pusher) gives the
// dataset's own figures with the shipped model, which reads the pusher: on data whose pusher is
// drawn per scene and on data with one pusher. The figures agree to 1e-9, not to the bit: the JSON
// reader normalises each direction (docs/json-formats.md), the dataset keeps the stored numbers.
// --hide-material scores a model with material inputs as a robot that is not told: every object's
// friction and mass cleared before prediction (an independent computation gives its figure); told,
// the figure differs; a model without material inputs gives the same figure either way.
TEST_F(EvalCli, HideMaterialScoresTheRobotThatIsNotTold) {
  Architecture told = test_architecture();
  told.set_material_inputs(true);
  const ModelParams told_params = ModelParams::random(told, 6);
  write_weights((dir / "material.pgnw").string(), told_params);
  std::vector<PushRecord> known = records;
  for (std::size_t k = 0; k < known.size(); ++k) {
    for (Object& o : known[k].before.objects) o.friction = 0.2 + 0.01 * static_cast<double>(k % 50), o.mass = 2.5;
  }
  test::write_jsonl((dir / "known.jsonl").string(), known);
  const auto mean_cm = [&](const std::string& weights, const std::string& extra) {
    const CliResult r = run_cli(
        "eval --json --weights " + (dir / weights).string() + " --data " + (dir / "known.jsonl").string() + extra,
        false);
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["material"], extra.empty() ? "as recorded" : "hidden");
    return j["position_error_cm"]["mean"].get<double>();
  };
  const double hidden = mean_cm("material.pgnw", " --hide-material"), as_told = mean_cm("material.pgnw", "");
  Predictor predictor{Model(told_params)};
  RunningStats pos;
  std::vector<Scene> after;
  for (PushRecord rec : known) {
    for (Object& o : rec.before.objects) o.friction.reset(), o.mass.reset();
    predictor.predict(std::span(&rec.before, 1), std::span(&rec.push, 1), after);
    for (std::size_t i = 0; i < rec.before.objects.size(); ++i) {
      const Vec3 &p = after[0].objects[i].position, &t = rec.after.objects[i].position;
      pos.add(100 * std::hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]));
    }
  }
  EXPECT_NEAR(hidden, pos.mean(), 1e-6);
  EXPECT_NE(as_told, hidden);
  EXPECT_EQ(mean_cm("w.pgnw", " --hide-material"), mean_cm("w.pgnw", ""));
}

TEST_F(EvalCli, JsonLinesConvertedFromADatasetGiveItsFigures) {
  const std::string weights = "weights/pushgn-general-v3.pgnw";
  if (!fs::exists(weights)) GTEST_SKIP() << "needs " << weights;
  const auto eval_json = [&](const std::string& data, const std::string& extra = "") {
    const CliResult r = run_cli("eval --json --split test --weights " + weights + " --data " + data + extra, false);
    EXPECT_EQ(r.code, 0) << r.out;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  };
  for (const std::string name : {"regression-general-v2", "regression-v2"}) {
    SCOPED_TRACE(name);
    const std::string dataset = "tests/data/" + name + ".pgnd", jsonl = (dir / (name + ".jsonl")).string();
    ASSERT_EQ(run_cli("convert " + dataset + " " + jsonl).code, 0);
    const nlohmann::json want = eval_json(dataset), got = eval_json(jsonl);
    ASSERT_GT(want["pushes"].get<long long>(), 100);
    EXPECT_EQ(got["data"], jsonl);
    expect_same_figures(want, got);
  }

  // The one-pusher set's records without their pusher: unknown, unless --pusher says it (then the
  // same figures again); a wrong one gives other figures, so the model does read it.
  const std::string stripped = (dir / "stripped.jsonl").string();
  {
    std::ifstream in(dir / "regression-v2.jsonl");
    std::ofstream out(stripped);
    for (std::string line; std::getline(in, line);) {
      nlohmann::json record = nlohmann::json::parse(line);
      ASSERT_EQ(record.at("pusher"), (nlohmann::json{{"depth", 0.03}, {"width", 0.08}}));
      record.erase("pusher");
      out << record.dump() << "\n";
    }
  }
  const CliResult unknown = run_cli("eval --weights " + weights + " --data " + stripped);
  EXPECT_EQ(unknown.code, 1);
  EXPECT_NE(unknown.out.find("stripped.jsonl:1: the pusher of this push is unknown"), std::string::npos) << unknown.out;
  nlohmann::json told = eval_json(stripped, " --pusher 0.08,0.03");
  EXPECT_EQ(told["pusher"], (nlohmann::json{{"width", 0.08}, {"depth", 0.03}}));
  told["pusher"] = nullptr;
  expect_same_figures(eval_json("tests/data/regression-v2.pgnd"), told);
  const nlohmann::json wrong = eval_json(stripped, " --pusher 0.06,0.045");
  EXPECT_GT(
      std::abs(wrong["position_error_cm"]["mean"].get<double>() - told["position_error_cm"]["mean"].get<double>()),
      0.01 * told["position_error_cm"]["mean"].get<double>());

  // The dataset's generator settings and another --pusher, or a record's pusher, conflict.
  CliResult conflict =
      run_cli("eval --weights " + weights + " --data tests/data/regression-v2.pgnd --pusher 0.09,0.03");
  EXPECT_EQ(conflict.code, 1);
  EXPECT_NE(conflict.out.find("tests/data/regression-v2.pgnd: --pusher 0.09 x 0.03 m differs from the generator "
                              "settings' 0.08 x 0.03 m"),
            std::string::npos)
      << conflict.out;
  conflict = run_cli("eval --weights " + weights + " --data tests/data/regression-general-v2.pgnd --pusher 0.08,0.03");
  EXPECT_EQ(conflict.code, 1);
  EXPECT_NE(conflict.out.find("--pusher 0.08 x 0.03 m differs from the generator settings' "), std::string::npos)
      << conflict.out;
  EXPECT_NE(conflict.out.find(" of scene "), std::string::npos) << conflict.out;
}

}  // namespace
}  // namespace pushgn::eval
