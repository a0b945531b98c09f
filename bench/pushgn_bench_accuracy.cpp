// pushgn-bench-accuracy: what bf16 or int8 costs in accuracy. Predicts every push of a dataset with
// the fp32 path of the runtime and with the other and reports both Table III errors
// (docs/accuracy.md) and their difference; the budgets are +0.05 cm mean position error for bf16,
// +0.03 cm and +0.1 deg for int8.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "pushgn/pushgn.hpp"
#include "trainer/accuracy.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace {

int usage(int code) {
  std::fputs(
      "usage: pushgn-bench-accuracy --weights W.pgnw --data D [--split all|train|validation|test]\n"
      "                             [--precision bf16|int8] [--allow-unfinished]\n"
      "Predicts every push of D (default split: test) with fp32 and with bf16 (or int8) and prints\n"
      "the mean position and orientation errors of both, their difference, the largest position\n"
      "difference between the two predictions of one object, and how many objects' two\n"
      "predictions lie over 1 cm apart.\n",
      code == 0 ? stdout : stderr);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushgn;
  std::string weights, data, split = "test";
  bool unfinished = false;
  Precision other = Precision::bf16;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(usage(2));
      return argv[++i];
    };
    if (a == "--weights")
      weights = value();
    else if (a == "--data")
      data = value();
    else if (a == "--split")
      split = value();
    else if (a == "--precision") {
      const std::string p = value();
      if (p != "bf16" && p != "int8") return usage(2);
      other = p == "int8" ? Precision::int8 : Precision::bf16;
    } else if (a == "--allow-unfinished")
      unfinished = true;
    else if (a == "--help" || a == "-h")
      return usage(0);
    else
      return usage(2);
  }
  if (weights.empty() || data.empty()) return usage(2);
  try {
    const Model model = Model::load(weights);
    Predictor fp32(model, PredictorOptions{0, Isa::automatic, Precision::fp32});
    Predictor bf16(model, PredictorOptions{0, Isa::automatic, other});
    const char* name = precision_name(other);
    eval::PushSource source(data, eval::parse_split_option(split),
                            unfinished ? data::OpenMode::allow_unfinished : data::OpenMode::finished_only);
    eval::AccuracyTable table32, table16;
    double largest_cm = 0;
    long long objects = 0, apart = 0;  // objects, and those whose two predictions lie over 1 cm apart
    std::vector<PushRecord> records;
    std::vector<Scene> scenes, out32, out16;
    std::vector<Push> pushes;
    std::vector<Pusher> pusher_sizes;
    std::optional<eval::ScenePushers> pushers;  // a model with pusher inputs gets each scene's own
    if (model.architecture().pusher_inputs) pushers.emplace(source.metadata_json(), data);
    const auto flush = [&] {
      scenes.clear();
      pushes.clear();
      pusher_sizes.clear();
      for (const PushRecord& r : records) {
        scenes.push_back(r.before);
        pushes.push_back(r.push);
        if (pushers) pusher_sizes.push_back(pushers->of(r));
      }
      fp32.predict(scenes, pushes, pusher_sizes, out32);
      bf16.predict(scenes, pushes, pusher_sizes, out16);
      for (std::size_t i = 0; i < records.size(); ++i) {
        table32.add(records[i].before, records[i].after, out32[i]);
        table16.add(records[i].before, records[i].after, out16[i]);
        for (std::size_t k = 0; k < out32[i].objects.size(); ++k) {
          const Vec3 &a = out32[i].objects[k].position, &b = out16[i].objects[k].position;
          const double cm = 100 * std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
          largest_cm = std::max(largest_cm, cm);
          ++objects;
          apart += cm > 1.0 ? 1 : 0;
        }
      }
      records.clear();
    };
    for (PushRecord r; source.next(r);) {
      records.push_back(std::move(r));
      if (records.size() == 512) flush();
    }
    if (!records.empty()) flush();
    if (table32.pushes() == 0) throw Error(data + ": no pushes in split " + split);
    const auto& a = table32.all();
    const auto& b = table16.all();
    std::printf("weights %s, data %s (split %s, %lld pushes), ISA %s\n", weights.c_str(), data.c_str(), split.c_str(),
                table32.pushes(), isa_name(fp32.options().isa));
    std::printf("%-6s %22s %22s\n", "", "position error cm", "orientation error deg");
    std::printf("%-6s %14.4f (%5.3f) %14.4f (%5.3f)\n", "fp32", a.position_cm.mean(), a.position_cm.std(),
                a.orientation_deg.mean(), a.orientation_deg.std());
    std::printf("%-6s %14.4f (%5.3f) %14.4f (%5.3f)\n", name, b.position_cm.mean(), b.position_cm.std(),
                b.orientation_deg.mean(), b.orientation_deg.std());
    std::printf("%s - fp32: %+.4f cm, %+.4f deg (budget %s); largest position difference %.4f cm\n", name,
                b.position_cm.mean() - a.position_cm.mean(), b.orientation_deg.mean() - a.orientation_deg.mean(),
                other == Precision::int8 ? "+0.03 cm, +0.1 deg" : "+0.05 cm", largest_cm);
    std::printf("objects whose two predictions lie over 1 cm apart: %lld of %lld (%.4f %%)\n", apart, objects,
                objects > 0 ? 100.0 * double(apart) / double(objects) : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-bench-accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
