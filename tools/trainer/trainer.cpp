// pushgn-train's loop (docs/training.md).
#include "trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "motion.hpp"
#include "push_graphs.hpp"
#include "push_source.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/version.hpp"
#include "torch_model.hpp"

namespace pushgn::train {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kLossNodeFeatures = kNodeFeatures - 3;  // the loss leaves out the box size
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
  nlohmann::json description = nlohmann::json::array();
};

Data load_data(const TrainSettings& s, std::FILE* log) {
  Data d{PushGraphs(s.arch.box_frames), PushGraphs(s.arch.box_frames)};
  PushRecord record;
  std::int64_t skipped = 0, tipped = 0;
  for (const std::string& path : s.data) {
    eval::PushSource source(path, std::nullopt, data::OpenMode::allow_unfinished);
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
            d.train.add(record);
            ++train;
          }
          break;
        case data::Split::validation:
          if (d.validation.size() < s.max_validation_pushes) {
            d.validation.add(record);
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
  if (d.train.size() < 2) throw Error("training data: fewer than 2 training pushes");
  if (d.validation.size() < 1)
    throw Error("training data: no validation pushes (the split is by scene; use more scenes)");
  return d;
}

// The loss of docs/model.md: MSE over node features without size, plus MSE over edge features.
torch::Tensor loss_of(const NetworkOutput& y, const NetworkOutput& target) {
  torch::Tensor loss =
      torch::mse_loss(y.nodes.narrow(1, 0, kLossNodeFeatures), target.nodes.narrow(1, 0, kLossNodeFeatures));
  if (y.edges.size(0) > 0) loss = loss + torch::mse_loss(y.edges, target.edges);
  return loss;
}

struct Validation {
  double loss = std::numeric_limits<double>::infinity();
  double position_cm = 0, orientation_deg = 0;
};

// Eval-mode loss and mean position / orientation errors over the validation pushes.
Validation validate(GraphNetwork& net, const PushGraphs& val) {
  torch::NoGradGuard no_grad;
  net->eval();
  double loss_sum = 0, pos_sum = 0, rot_sum = 0;
  std::int64_t objects = 0;
  for (std::int64_t first = 0; first < val.size(); first += kEvalBatch) {
    const std::int64_t count = std::min(kEvalBatch, val.size() - first);
    const TrainingBatch b = to_tensors(val.range(first, count));
    const NetworkOutput y = net->forward(b.input);
    loss_sum += loss_of(y, net->targets(b.input, b.after_nodes, b.after_edges)).item<double>() * count;
    const NetworkOutput pred = net->predict(b.input);
    const torch::Tensor p = pred.nodes.contiguous(), t = b.after_nodes.contiguous();
    const float *pp = p.data_ptr<float>(), *tp = t.data_ptr<float>();
    for (std::int64_t i = 0; i < p.size(0); ++i) {
      const float *pi = pp + i * kNodeFeatures, *ti = tp + i * kNodeFeatures;
      pos_sum += 100 * std::hypot(pi[0] - ti[0], pi[1] - ti[1], pi[2] - ti[2]);
      Mat3 rp, rt;
      for (int k = 0; k < 9; ++k) {
        rp[k] = pi[3 + k];
        rt[k] = ti[3 + k];
      }
      rot_sum += rotation_angle(nearest_rotation(rp), nearest_rotation(rt)) * 180.0 / M_PI;
    }
    objects += p.size(0);
  }
  net->train();
  return {loss_sum / static_cast<double>(val.size()), pos_sum / static_cast<double>(objects),
          rot_sum / static_cast<double>(objects)};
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

// Everything a resumed run needs beyond the module and optimizer.
struct Progress {
  int epoch = 0;
  std::int64_t step_in_epoch = 0, step = 0;
  double train_seconds = 0;  // over all runs
  Validation best;
  std::int64_t best_step = -1;
  std::uint32_t data_checksum = 0, validation_checksum = 0;
};

torch::Tensor scalar(double v) { return torch::tensor({v}, torch::kFloat64); }

void save_checkpoint(const std::string& dir, GraphNetwork& net, torch::optim::Adam& opt, const Progress& p) {
  torch::serialize::OutputArchive archive, model, optimizer;
  net->save(model);
  opt.save(optimizer);
  archive.write("model", model);
  archive.write("optimizer", optimizer);
  archive.write("epoch", scalar(p.epoch));
  archive.write("step_in_epoch", scalar(static_cast<double>(p.step_in_epoch)));
  archive.write("step", scalar(static_cast<double>(p.step)));
  archive.write("train_seconds", scalar(p.train_seconds));
  archive.write("best_loss", scalar(p.best.loss));
  archive.write("best_position_cm", scalar(p.best.position_cm));
  archive.write("best_orientation_deg", scalar(p.best.orientation_deg));
  archive.write("best_step", scalar(static_cast<double>(p.best_step)));
  archive.write("data_checksum", scalar(p.data_checksum));
  archive.write("validation_checksum", scalar(p.validation_checksum));
  const std::string tmp = dir + "/checkpoint.pt.tmp";
  archive.save_to(tmp);
  std::filesystem::rename(tmp, dir + "/checkpoint.pt");  // atomic: a crash leaves the previous one
}

double read_scalar(torch::serialize::InputArchive& a, const char* key) {
  torch::Tensor t;
  a.read(key, t);
  return t.item<double>();
}

void load_checkpoint(const std::string& path, GraphNetwork& net, torch::optim::Adam& opt, Progress& p) {
  torch::serialize::InputArchive archive, model, optimizer;
  archive.load_from(path);
  archive.read("model", model);
  archive.read("optimizer", optimizer);
  net->load(model);
  opt.load(optimizer);
  p.epoch = static_cast<int>(read_scalar(archive, "epoch"));
  p.step_in_epoch = static_cast<std::int64_t>(read_scalar(archive, "step_in_epoch"));
  p.step = static_cast<std::int64_t>(read_scalar(archive, "step"));
  p.train_seconds = read_scalar(archive, "train_seconds");
  p.best.loss = read_scalar(archive, "best_loss");
  p.best.position_cm = read_scalar(archive, "best_position_cm");
  p.best.orientation_deg = read_scalar(archive, "best_orientation_deg");
  p.best_step = static_cast<std::int64_t>(read_scalar(archive, "best_step"));
  p.data_checksum = static_cast<std::uint32_t>(read_scalar(archive, "data_checksum"));
  p.validation_checksum = static_cast<std::uint32_t>(read_scalar(archive, "validation_checksum"));
}

nlohmann::json settings_json(const TrainSettings& s) {
  return {{"epochs", s.epochs},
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
          {"max_train_pushes", s.max_train_pushes},
          {"max_validation_pushes", s.max_validation_pushes},
          {"min_objects", s.min_objects},
          {"max_objects", s.max_objects},
          {"keep_tipped", s.keep_tipped},
          {"process_steps", s.arch.steps},
          {"latent", {s.arch.node_latent, s.arch.edge_latent, s.arch.global_latent}},
          {"output", s.arch.output == OutputMode::delta ? "delta" : "absolute"},
          {"box_frames", s.arch.box_frames == BoxFrames::canonical ? "canonical" : "given"},
          {"loss", "MSE(node features without size) + MSE(edge features), normalised targets"},
          {"optimizer", "Adam"}};
}

void write_model(const std::string& path, const GraphNetwork& net, const TrainSettings& s, const Data& d,
                 const Progress& p, const Validation& v) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", p.data_checksum);
  const nlohmann::json meta = {{"producer", std::string("pushgn-train ") + kVersion},
                               {"torch", TORCH_VERSION},
                               {"data", d.description},
                               {"data_crc32", crc},
                               {"train_pushes", d.train.size()},
                               {"settings", settings_json(s)},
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
  write_weights(tmp, net->export_params(meta.dump()));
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
  if (s.resume && s.checkpoint_dir.empty()) throw Error("train: --resume needs a checkpoint directory");
  s.arch.validate();
}

}  // namespace

TrainResult train(const TrainSettings& s, std::FILE* log) {
  check_settings(s);
  const Clock::time_point start = Clock::now();
  torch::set_num_threads(s.threads);
  torch::manual_seed(s.seed);

  Data d = load_data(s, log);
  const std::int64_t steps_per_epoch = std::max<std::int64_t>(1, d.train.size() / s.batch);
  const std::int64_t batch = std::min<std::int64_t>(s.batch, d.train.size());
  const std::int64_t total_steps = steps_per_epoch * s.epochs;
  const std::int64_t schedule_steps = s.schedule_steps > 0 ? s.schedule_steps : total_steps;
  std::fprintf(log, "prepared %lld training and %lld validation pushes in %.1f s; %lld steps per epoch\n",
               static_cast<long long>(d.train.size()), static_cast<long long>(d.validation.size()),
               seconds_since(start), static_cast<long long>(steps_per_epoch));

  GraphNetwork net(s.arch, d.train.normalisation(s.arch.output, s.min_std));
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(s.lr));
  Progress p;
  p.data_checksum = d.train.checksum();
  p.validation_checksum = d.validation.checksum();
  const std::string checkpoint = s.checkpoint_dir.empty() ? "" : s.checkpoint_dir + "/checkpoint.pt";
  if (!s.checkpoint_dir.empty()) std::filesystem::create_directories(s.checkpoint_dir);
  if (s.resume && std::filesystem::exists(checkpoint)) {
    const std::uint32_t checksum = p.data_checksum, validation_checksum = p.validation_checksum;
    load_checkpoint(checkpoint, net, opt, p);  // normalisation comes with the module buffers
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
  net->train();

  TrainResult result;
  std::vector<double> recent;  // losses since the last progress line
  std::vector<double> first_losses, last_losses;
  Clock::time_point last_checkpoint = Clock::now(), last_progress = Clock::now(), run_start = Clock::now();
  std::int64_t samples_this_run = 0;
  double train_seconds_at_start = p.train_seconds;
  bool out_of_time = false;

  auto on_validation = [&](const Validation& v) {
    const bool better = v.loss < p.best.loss;
    std::fprintf(log, "validation at step %lld: loss %.5f, position %.3f cm, orientation %.3f deg%s\n",
                 static_cast<long long>(p.step), v.loss, v.position_cm, v.orientation_deg, better ? " (best)" : "");
    if (better) {
      p.best = v;
      p.best_step = p.step;
      write_model(s.out, net, s, d, p, v);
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
      for (auto& group : opt.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      const std::int64_t first = p.step_in_epoch * batch;
      const TrainingBatch b = to_tensors(
          d.train.batch(std::span(order).subspan(first, batch),
                        s.mirror ? std::span(mirror).subspan(first, batch) : std::span<const std::uint8_t>{}));
      const torch::Tensor loss = loss_of(net->forward(b.input), net->targets(b.input, b.after_nodes, b.after_edges));
      opt.zero_grad();
      loss.backward();
      if (s.clip_grad_norm > 0) torch::nn::utils::clip_grad_norm_(net->parameters(), s.clip_grad_norm);
      opt.step();
      ++p.step;
      samples_this_run += batch;
      const double l = loss.item<double>();
      if (!std::isfinite(l))
        throw Error("train: loss became " + std::to_string(l) + " at step " + std::to_string(p.step));
      recent.push_back(l);
      if (first_losses.size() < 10) first_losses.push_back(l);
      last_losses.push_back(l);
      if (last_losses.size() > 10) last_losses.erase(last_losses.begin());
      p.train_seconds = train_seconds_at_start + seconds_since(run_start);

      if (seconds_since(last_progress) >= s.progress_every_s) {
        const double rate = samples_this_run / seconds_since(run_start);
        const double left = static_cast<double>(total_steps - p.step) * batch / rate;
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
        on_validation(validate(net, d.validation));
      }
      if (!checkpoint.empty() && seconds_since(last_checkpoint) >= s.checkpoint_every_s) {
        Progress next = p;
        ++next.step_in_epoch;
        save_checkpoint(s.checkpoint_dir, net, opt, next);
        last_checkpoint = Clock::now();
      }
      if (s.time_budget_s > 0 && seconds_since(start) >= s.time_budget_s) {
        ++p.step_in_epoch;
        out_of_time = true;
        std::fprintf(log, "time budget of %.0f s reached at step %lld\n", s.time_budget_s,
                     static_cast<long long>(p.step));
        break;
      }
    }
    if (!out_of_time) {
      ++p.epoch;
      p.step_in_epoch = 0;
    }
    on_validation(validate(net, d.validation));
  }
  if (!checkpoint.empty()) save_checkpoint(s.checkpoint_dir, net, opt, p);
  if (p.best_step < 0) on_validation(validate(net, d.validation));  // resumed after the last epoch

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
