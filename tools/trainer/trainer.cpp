// pushgn-train's loop (docs/training.md), the same for every backend (training_backend.hpp).
#include "trainer/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <random>

#include "dataset/motion.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/model.hpp"
#include "pushgn/version.hpp"
#include "trainer/loss.hpp"
#include "trainer/push_graphs.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace pushgn::train {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kEvalBatch = 1024;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lldh%02lldm%02llds", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// The splits of a run, graphs pre-built.
struct Data {
  PushGraphs train, validation;
  ObjectCounts train_objects = {};  // the fewest and most objects of the training pushes
  nlohmann::json description = nlohmann::json::array();
};

// The smallest range holding both (an unknown one holds nothing).
ObjectCounts merged(const ObjectCounts& a, const ObjectCounts& b) {
  if (!a.known()) return b;
  if (!b.known()) return a;
  return {std::min(a.min, b.min), std::max(a.max, b.max)};
}

Data load_data(const TrainSettings& s, std::FILE* log) {
  const double radius = s.arch.edge_radius_mm / 1000.0;
  Data d{PushGraphs(s.arch.box_frames, radius), PushGraphs(s.arch.box_frames, radius)};
  PushRecord record;
  std::int64_t skipped = 0, tipped = 0;
  for (const std::string& path : s.data) {
    eval::PushSource source(path, std::nullopt, data::OpenMode::allow_unfinished);
    std::optional<eval::ScenePushers> pushers;  // only a model with pusher inputs reads them
    if (s.arch.pusher_inputs) pushers.emplace(source.metadata_json(), path);
    const auto pusher_of = [&](const PushRecord& r) { return pushers ? pushers->of(r, source.line()) : Pusher{}; };
    std::int64_t train = 0, validation = 0, test = 0;
    while (source.next(record)) {
      if (record.scene_id < 0)
        throw Error(path + ": push record without a \"scene\" id; training needs it for the split");
      const int n = static_cast<int>(record.before.objects.size());
      if (n < s.min_objects || n > s.max_objects) {
        ++skipped;
        continue;
      }
      // One tipped box in a whole dataset is enough to wreck a run: while it lies on another face
      // (the push that tipped it and every later push of its scene) its up-axis rotation entries
      // change by ~0.1 where every other push changes them by ~1e-4, so their normalised targets
      // reach ~1e3 and a batch's loss ~1e4 (seen as loss spikes and a stalled run).
      if (!s.keep_tipped && data::split_of_scene(static_cast<std::uint64_t>(record.scene_id)) != data::Split::test &&
          data::any_off_base(record)) {
        ++tipped;
        continue;
      }
      switch (data::split_of_scene(static_cast<std::uint64_t>(record.scene_id))) {
        case data::Split::train:
          if (s.max_train_pushes == 0 || d.train.size() < s.max_train_pushes) {
            d.train.add(record, pusher_of(record));
            d.train_objects = merged(d.train_objects, {n, n});
            ++train;
          }
          break;
        case data::Split::validation:
          if (d.validation.size() < s.max_validation_pushes) {
            d.validation.add(record, pusher_of(record));
            ++validation;
          }
          break;
        case data::Split::test:
          ++test;
          break;
      }
    }
    if (!source.finished())
      std::fprintf(log, "data %s: unfinished file (generation running?): read its complete records\n", path.c_str());
    nlohmann::json generator = nlohmann::json::parse(source.metadata_json(), nullptr, false);
    if (!generator.is_object()) generator = nlohmann::json::object();
    d.description.push_back({{"file", std::filesystem::path(path).filename().string()},
                             {"finished", source.finished()},
                             {"train_pushes_used", train},
                             {"validation_pushes_used", validation},
                             {"test_pushes_seen", test},
                             // The generator's settings: the physics the model learned (evalplan reads it).
                             {"metadata", generator}});
    std::fprintf(log, "data %s: %lld training, %lld validation pushes used (%lld test pushes left out)\n", path.c_str(),
                 static_cast<long long>(train), static_cast<long long>(validation), static_cast<long long>(test));
  }
  if (skipped) std::fprintf(log, "data: %lld pushes outside --objects left out\n", static_cast<long long>(skipped));
  if (tipped) {
    std::fprintf(log, "data: %lld training/validation pushes with a tipped box left out (--keep-tipped keeps them)\n",
                 static_cast<long long>(tipped));
  }
  if (s.arch.edge_radius_mm > 0 && d.train.size() > 0) {
    double complete = 0;
    for (std::int64_t i = 0; i < d.train.size(); ++i) complete += double(d.train.objects(i)) * (d.train.objects(i) - 1);
    std::fprintf(log, "graphs: edge rule r = %.3f m keeps %lld of the complete graphs' %.0f edges (%.1f %%)\n", radius,
                 static_cast<long long>(d.train.edges()), complete,
                 complete > 0 ? 100.0 * double(d.train.edges()) / complete : 100.0);
  }
  if (d.train.size() < 2) throw Error("training data: fewer than 2 training pushes");
  if (d.validation.size() < 1)
    throw Error("training data: no validation pushes (the split is by scene; use more scenes)");
  return d;
}

// Eval-mode loss (the training loss of docs/model.md on normalised targets: MSE over the node
// features without the size plus MSE over the edge features) and mean position / orientation
// errors over the validation pushes, of the exported model as the runtime predicts with it. With
// normalised targets the loss term of a feature is ((predicted - true) / output std)^2 in either
// output mode.
Validation validate(const ModelParams& params, const PushGraphs& val, int threads) {
  PredictorOptions options;
  options.threads = threads;
  Predictor predictor(Model(params), options);
  const std::vector<float>& node_std = params.node_out.std;
  const std::vector<float>& edge_std = params.edge_out.std;
  double pos_sum = 0, rot_sum = 0;
  std::int64_t nodes = 0;
  SquaredErrorLoss loss;
  GraphPrediction pred;
  for (std::int64_t first = 0; first < val.size(); first += kEvalBatch) {
    const PushBatch b = val.range(first, std::min(kEvalBatch, val.size() - first));
    loss.add_rows(b.total_nodes(), b.total_edges());
    predictor.predict_graphs(to_graph_batch(b), pred);
    for (std::int32_t i = 0; i < b.total_nodes(); ++i) {
      const float* pi = pred.nodes.data() + std::size_t(i) * kNodeFeatures;
      const float* ti = b.after_nodes.data() + std::size_t(i) * kNodeFeatures;
      for (int c = 0; c < kLossNodeFeatures; ++c) {
        loss.add_node((double(pi[c]) - ti[c]) / node_std[c]);
      }
      pos_sum += 100 * std::hypot(pi[0] - ti[0], pi[1] - ti[1], pi[2] - ti[2]);
      if (b.shapes[std::size_t(i) * kShapeFeatures] == 1.0f) {  // a box: its rotation block
        Mat3 rp, rt;
        for (int k = 0; k < 9; ++k) {
          rp[k] = pi[3 + k];
          rt[k] = ti[3 + k];
        }
        rot_sum += rotation_angle(nearest_rotation(rp), nearest_rotation(rt)) * 180.0 / M_PI;
      } else {  // a cylinder: the angle between the axis lines of its a a^T blocks
        const Vec3 at = cylinder_axis_from_features(ti, {0, 0, 1});
        const Vec3 ap = cylinder_axis_from_features(pi, at);
        const double c = std::abs(ap[0] * at[0] + ap[1] * at[1] + ap[2] * at[2]);
        rot_sum += std::acos(std::min(1.0, c)) * 180.0 / M_PI;
      }
    }
    for (std::int32_t j = 0; j < b.total_edges(); ++j) {
      for (int c = 0; c < kEdgeFeatures; ++c) {
        const std::size_t at = std::size_t(j) * kEdgeFeatures + c;
        loss.add_edge((double(pred.edges[at]) - b.after_edges[at]) / edge_std[c]);
      }
    }
    nodes += b.total_nodes();
  }
  return {loss.value(), pos_sum / double(nodes), rot_sum / double(nodes)};
}

// The push order of an epoch: a seeded shuffle, the same for the same (seed, epoch).
std::vector<std::int64_t> epoch_order(std::int64_t n, std::uint64_t seed, int epoch) {
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(epoch) + 1);
  for (std::int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % static_cast<std::uint64_t>(i + 1)]);
  return order;
}

double learning_rate(const TrainSettings& s, std::int64_t step, std::int64_t total_steps, int epoch) {
  if (s.schedule == "constant") return s.lr;
  if (s.schedule == "step") return s.lr * std::pow(s.lr_decay, epoch / std::max(1, s.lr_step_epochs));
  const double f =
      std::min(1.0, static_cast<double>(step) / static_cast<double>(std::max<std::int64_t>(1, total_steps)));
  return s.lr_min + 0.5 * (s.lr - s.lr_min) * (1 + std::cos(M_PI * f));
}

}  // namespace

nlohmann::json settings_json(const TrainSettings& s, const std::string& backend) {
  nlohmann::json j = {{"backend", backend},
                      {"epochs", s.epochs},
                      {"batch", s.batch},
                      {"lr", s.lr},
                      {"schedule", s.schedule},
                      {"schedule_steps", s.schedule_steps},
                      {"lr_min", s.lr_min},
                      {"lr_decay", s.lr_decay},
                      {"lr_step_epochs", s.lr_step_epochs},
                      {"clip_grad_norm", s.clip_grad_norm},
                      {"min_std", s.min_std},
                      {"mirror", s.mirror},
                      {"seed", s.seed},
                      {"threads", s.threads},
                      {"time_budget_s", s.time_budget_s},
                      {"max_steps", s.max_steps},
                      {"max_train_pushes", s.max_train_pushes},
                      {"max_validation_pushes", s.max_validation_pushes},
                      {"min_objects", s.min_objects},
                      {"max_objects", s.max_objects},
                      {"keep_tipped", s.keep_tipped},
                      {"process_steps", s.arch.steps},
                      {"latent", {s.arch.node_latent, s.arch.edge_latent, s.arch.global_latent}},
                      {"output", s.arch.output == OutputMode::delta ? "delta" : "absolute"},
                      {"box_frames", s.arch.box_frames == BoxFrames::canonical ? "canonical" : "given"},
                      {"pusher_inputs", s.arch.pusher_inputs},
                      {"aggregation", aggregation_name(s.arch.aggregation)},
                      {"loss", "MSE(node features without size) + MSE(edge features), normalised targets"},
                      {"optimizer", "Adam"}};
  // Written only when on, so that the settings (and model files) of runs without them keep their bytes.
  if (s.arch.shape_inputs) j["shape_inputs"] = true;
  if (s.arch.edge_radius_mm > 0) j["edge_radius_m"] = s.arch.edge_radius_mm / 1000.0;
  if (s.arch.material_inputs) {
    j["material_inputs"] = true;
    j["material_dropout"] = s.material_dropout;
  }
  return j;
}

namespace {

// Writes `model` (the exported model that was validated) with the run's metadata.
void write_model(const std::string& path, ModelParams model, const TrainingBackend& backend, const TrainSettings& s,
                 const Data& d, const RunProgress& p, const Validation& v) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", p.data_checksum);
  const nlohmann::json meta = {{"producer", std::string("pushgn-train ") + kVersion},
                               {"backend", backend.name()},
                               {"data", d.description},
                               {"data_crc32", crc},
                               {"train_pushes", d.train.size()},
                               {"settings", settings_json(s, backend.name())},
                               {"trained",
                                {{"steps", p.step},
                                 {"epochs", static_cast<double>(p.step) / static_cast<double>(std::max<std::int64_t>(
                                                                              1, d.train.size() / s.batch))},
                                 {"train_seconds", p.train_seconds}}},
                               {"validation",
                                {{"pushes", d.validation.size()},
                                 {"loss", v.loss},
                                 {"position_error_cm", v.position_cm},
                                 {"orientation_error_deg", v.orientation_deg}}}};
  const std::string tmp = path + ".tmp";
  model.metadata_json = meta.dump();
  model.trained_objects = p.trained_objects;  // the descriptor's record (docs/weight-format.md)
  write_weights(tmp, model);
  std::filesystem::rename(tmp, path);
}

void check_settings(const TrainSettings& s) {
  if (s.data.empty()) throw Error("train: no data files");
  if (s.out.empty()) throw Error("train: no output weight file");
  if (s.batch < 2) throw Error("train: batch must be at least 2 graphs (batch norm needs statistics)");
  if (s.epochs < 1) throw Error("train: epochs must be at least 1");
  if (!(s.lr > 0)) throw Error("train: learning rate must be positive");
  if (s.schedule != "constant" && s.schedule != "cosine" && s.schedule != "step") {
    throw Error("train: unknown schedule '" + s.schedule + "' (constant, cosine, step)");
  }
  if (!(s.clip_grad_norm >= 0)) throw Error("train: --clip-grad must be 0 (off) or positive");
  if (!(s.min_std >= 0) || !std::isfinite(s.min_std)) throw Error("train: --min-std must be 0 (no floor) or positive");
  if (s.threads < 1) throw Error("train: threads must be at least 1");
  if (s.max_steps < 0) throw Error("train: --max-steps must be 0 (no limit) or positive");
  if (s.resume && s.checkpoint_dir.empty()) throw Error("train: --resume needs a checkpoint directory");
  s.arch.validate();
}

}  // namespace

TrainResult train(const TrainSettings& s, const BackendFactory& make_backend, std::FILE* log) {
  check_settings(s);
  const Clock::time_point start = Clock::now();

  Data d = load_data(s, log);
  const std::int64_t steps_per_epoch = std::max<std::int64_t>(1, d.train.size() / s.batch);
  const std::int64_t batch = std::min<std::int64_t>(s.batch, d.train.size());
  const std::int64_t total_steps = steps_per_epoch * s.epochs;
  const std::int64_t schedule_steps = s.schedule_steps > 0 ? s.schedule_steps : total_steps;
  std::fprintf(log, "prepared %lld training and %lld validation pushes in %.1f s; %lld steps per epoch\n",
               static_cast<long long>(d.train.size()), static_cast<long long>(d.validation.size()),
               seconds_since(start), static_cast<long long>(steps_per_epoch));

  const std::unique_ptr<TrainingBackend> backend =
      make_backend(s, d.train.normalisation(s.arch.output, s.min_std, node_input_schema(s.arch)));
  std::fprintf(log, "backend %s, %d threads\n", backend->name().c_str(), s.threads);
  RunProgress p;
  p.data_checksum = d.train.checksum();
  p.validation_checksum = d.validation.checksum();
  p.trained_objects = d.train_objects;
  const std::string checkpoint =
      s.checkpoint_dir.empty() ? "" : (std::filesystem::path(s.checkpoint_dir) / backend->checkpoint_name()).string();
  if (!s.checkpoint_dir.empty()) std::filesystem::create_directories(s.checkpoint_dir);
  if (s.resume && std::filesystem::exists(checkpoint)) {
    const std::uint32_t checksum = p.data_checksum, validation_checksum = p.validation_checksum;
    p = backend->load_checkpoint(checkpoint);  // the checkpoint's normalisation comes with it
    p.trained_objects = merged(p.trained_objects, d.train_objects);
    std::fprintf(log, "resumed %s: epoch %d, step %lld, %.0f s trained, best validation loss %.5f\n",
                 checkpoint.c_str(), p.epoch, static_cast<long long>(p.step), p.train_seconds, p.best.loss);
    if (p.data_checksum != checksum) {
      std::fprintf(log, "data changed since the checkpoint: keeping its normalisation, restarting the epoch\n");
      p.data_checksum = checksum;
      p.step_in_epoch = 0;
    }
    if (p.validation_checksum != validation_checksum) {
      // Losses on another validation set are not comparable: the next validation sets the best.
      std::fprintf(log, "validation pushes changed since the checkpoint: best model reset\n");
      p.validation_checksum = validation_checksum;
      p.best = Validation{};
      p.best_step = -1;
    }
  }
  TrainResult result;
  std::vector<double> recent;  // losses since the last progress line
  std::vector<double> first_losses, last_losses;
  Clock::time_point last_checkpoint = Clock::now(), last_progress = Clock::now(), run_start = Clock::now();
  std::int64_t samples_this_run = 0;
  double train_seconds_at_start = p.train_seconds;
  bool out_of_time = s.max_steps > 0 && p.step >= s.max_steps;  // a resumed run already there

  // Validates the model as exported now and keeps it as --out if it is the best so far.
  auto validate_now = [&] {
    ModelParams model = backend->export_params("{}");
    const Validation v = validate(model, d.validation, s.threads);
    const bool better = v.loss < p.best.loss;
    std::fprintf(log, "validation at step %lld: loss %.5f, position %.3f cm, orientation %.3f deg%s\n",
                 static_cast<long long>(p.step), v.loss, v.position_cm, v.orientation_deg, better ? " (best)" : "");
    if (better) {
      p.best = v;
      p.best_step = p.step;
      write_model(s.out, std::move(model), *backend, s, d, p, v);
    }
  };

  while (p.epoch < s.epochs && !out_of_time) {
    const std::vector<std::int64_t> order = epoch_order(d.train.size(), s.seed, p.epoch);
    std::vector<std::uint8_t> mirror;
    if (s.mirror) {
      for (std::int64_t i : order) mirror.push_back(static_cast<std::uint8_t>((i + p.epoch) & 1));
    }
    for (; p.step_in_epoch < steps_per_epoch; ++p.step_in_epoch) {
      const double lr = learning_rate(s, p.step, schedule_steps, p.epoch);
      const std::int64_t first = p.step_in_epoch * batch;
      const double l = backend->step(
          d.train.batch(std::span(order).subspan(first, batch),
                        s.mirror ? std::span(mirror).subspan(first, batch) : std::span<const std::uint8_t>{},
                        {s.arch.material_inputs ? s.material_dropout : 0.0,
                         s.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(p.step)}),
          lr);
      ++p.step;
      samples_this_run += batch;
      if (!std::isfinite(l))
        throw Error("train: loss became " + std::to_string(l) + " at step " + std::to_string(p.step));
      recent.push_back(l);
      if (first_losses.size() < 10) first_losses.push_back(l);
      last_losses.push_back(l);
      if (last_losses.size() > 10) last_losses.erase(last_losses.begin());
      p.train_seconds = train_seconds_at_start + seconds_since(run_start);

      if (seconds_since(last_progress) >= s.progress_every_s) {
        const double rate = samples_this_run / seconds_since(run_start);
        // The run ends after its epochs or at --max-steps, whichever comes first.
        const std::int64_t last_step = s.max_steps > 0 ? std::min(total_steps, s.max_steps) : total_steps;
        const double left = static_cast<double>(last_step - p.step) * batch / rate;
        std::fprintf(log, "epoch %d/%d step %lld/%lld loss %.5f lr %.2e | %.0f samples/s | ETA %s%s\n", p.epoch + 1,
                     s.epochs, static_cast<long long>(p.step_in_epoch + 1), static_cast<long long>(steps_per_epoch),
                     std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size(), lr, rate,
                     duration_text(left).c_str(),
                     s.time_budget_s > 0
                         ? (" (budget left " + duration_text(s.time_budget_s - seconds_since(start)) + ")").c_str()
                         : "");
        std::fflush(log);
        recent.clear();
        last_progress = Clock::now();
      }
      if (s.validate_every_steps > 0 && p.step % s.validate_every_steps == 0 && p.step_in_epoch + 1 < steps_per_epoch) {
        validate_now();
      }
      if (!checkpoint.empty() && seconds_since(last_checkpoint) >= s.checkpoint_every_s) {
        RunProgress next = p;
        ++next.step_in_epoch;
        backend->save_checkpoint(checkpoint, next);
        last_checkpoint = Clock::now();
      }
      const bool budget_spent = s.time_budget_s > 0 && seconds_since(start) >= s.time_budget_s;
      if (budget_spent || (s.max_steps > 0 && p.step >= s.max_steps)) {
        ++p.step_in_epoch;
        out_of_time = true;
        if (budget_spent) {
          std::fprintf(log, "time budget of %.0f s reached at step %lld\n", s.time_budget_s,
                       static_cast<long long>(p.step));
        } else {
          std::fprintf(log, "--max-steps %lld reached\n", static_cast<long long>(s.max_steps));
        }
        break;
      }
    }
    if (!out_of_time) {
      ++p.epoch;
      p.step_in_epoch = 0;
    }
    validate_now();
  }
  if (!checkpoint.empty()) backend->save_checkpoint(checkpoint, p);
  if (p.best_step < 0) validate_now();  // resumed after the last epoch

  result.steps = p.step;
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  result.first_loss = mean(first_losses);
  result.last_loss = mean(last_losses);
  result.best_validation_loss = p.best.loss;
  result.best_position_error_cm = p.best.position_cm;
  result.best_orientation_error_deg = p.best.orientation_deg;
  result.samples_per_s = samples_this_run / std::max(1e-9, seconds_since(run_start));
  result.finished = p.epoch >= s.epochs;
  std::fprintf(log, "done: %lld steps, best validation loss %.5f (step %lld), %.0f samples/s; best model in %s\n",
               static_cast<long long>(p.step), p.best.loss, static_cast<long long>(p.best_step), result.samples_per_s,
               s.out.c_str());
  return result;
}

}  // namespace pushgn::train
