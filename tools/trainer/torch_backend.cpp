// The LibTorch backend (torch_backend.hpp).
#include "trainer/torch_backend.hpp"

#include <ATen/Version.h>

#include <filesystem>

#include "trainer/torch_loss.hpp"
#include "trainer/torch_model.hpp"

namespace pushgn::train {
namespace {

torch::Tensor scalar(double v) { return torch::tensor({v}, torch::kFloat64); }

double read_scalar(torch::serialize::InputArchive& a, const char* key) {
  torch::Tensor t;
  a.read(key, t);
  return t.item<double>();
}

// The module, initialised from torch's generator seeded with the run's seed, on the run's threads.
GraphNetwork seeded_network(const TrainSettings& s, const Normalisation& norm) {
  torch::set_num_threads(s.threads);
  torch::manual_seed(s.seed);
  return GraphNetwork(s.arch, norm);
}

class TorchBackend final : public TrainingBackend {
 public:
  TorchBackend(const TrainSettings& s, const Normalisation& norm)
      : clip_(s.clip_grad_norm),
        net_(seeded_network(s, norm)),
        opt_(net_->parameters(), torch::optim::AdamOptions(s.lr)) {
    net_->train();
  }

  std::string name() const override { return std::string("libtorch ") + TORCH_VERSION; }

  double step(const PushBatch& batch, double lr) override {
    for (auto& group : opt_.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    const TrainingBatch b = to_tensors(batch);
    const torch::Tensor loss = loss_of(net_->forward(b.input), net_->targets(b.input, b.after_nodes, b.after_edges));
    opt_.zero_grad();
    loss.backward();
    if (clip_ > 0) torch::nn::utils::clip_grad_norm_(net_->parameters(), clip_);
    opt_.step();
    return loss.item<double>();
  }

  ModelParams export_params(const std::string& metadata_json) const override {
    return net_->export_params(metadata_json);
  }

  std::string checkpoint_name() const override { return "checkpoint.pt"; }

  void save_checkpoint(const std::string& path, const RunProgress& p) const override {
    torch::serialize::OutputArchive archive, model, optimizer;
    net_->save(model);
    opt_.save(optimizer);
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
    archive.write("trained_objects_min", scalar(p.trained_objects.min));
    archive.write("trained_objects_max", scalar(p.trained_objects.max));
    const std::string tmp = path + ".tmp";
    archive.save_to(tmp);
    std::filesystem::rename(tmp, path);  // atomic: a crash leaves the previous one
  }

  RunProgress load_checkpoint(const std::string& path) override {
    torch::serialize::InputArchive archive, model, optimizer;
    archive.load_from(path);
    archive.read("model", model);
    archive.read("optimizer", optimizer);
    net_->load(model);  // the normalisation comes with the module buffers
    opt_.load(optimizer);
    RunProgress p;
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
    // Absent from checkpoints written before the counts were kept: unknown.
    torch::Tensor lo, hi;
    if (archive.try_read("trained_objects_min", lo) && archive.try_read("trained_objects_max", hi)) {
      const double a = lo.item<double>(), b = hi.item<double>();
      const bool unknown = a == 0 && b == 0;
      if (!unknown && !(a >= 1 && a <= b && b <= kMaxTrainedObjects))
        throw Error(path + ": trained object counts " + std::to_string(a) + "-" + std::to_string(b) + " are invalid");
      p.trained_objects = {static_cast<int>(a), static_cast<int>(b)};
    }
    return p;
  }

 private:
  double clip_;
  mutable GraphNetwork net_;  // save() and export are logically const but not declared so
  mutable torch::optim::Adam opt_;
};

}  // namespace

std::unique_ptr<TrainingBackend> make_torch_backend(const TrainSettings& settings, const Normalisation& norm) {
  return std::make_unique<TorchBackend>(settings, norm);
}

}  // namespace pushgn::train
