// The native backend (native_backend.hpp).
#include "trainer/native/native_backend.hpp"

#include <algorithm>

#include "trainer/native/adam.hpp"
#include "trainer/native/checkpoint.hpp"
#include "trainer/native/kernel_dense.hpp"
#include "trainer/native/network.hpp"

namespace pushgn::train {
namespace {

using native::Adam;
using native::Checkpoint;
using native::KernelDense;
using native::Network;

std::unique_ptr<Network<float>> make_network(const Architecture& arch, const Normalisation& norm, int threads) {
  return std::make_unique<Network<float>>(arch, norm, std::make_unique<KernelDense>(threads));
}

class NativeBackend final : public TrainingBackend {
 public:
  NativeBackend(const TrainSettings& s, const Normalisation& norm)
      : settings_json_(settings_json(s, kName).dump()),
        arch_(s.arch),
        seed_(s.seed),
        threads_(s.threads),
        clip_(s.clip_grad_norm),
        net_(make_network(s.arch, norm, s.threads)),
        adam_(net_->parameters().size()) {
    net_->initialise(s.seed);
  }

  std::string name() const override { return kName; }

  double step(const PushBatch& batch, double lr) override {
    const double loss = net_->train_step(batch);
    adam_.step(net_->parameters(), net_->gradients(), lr, clip_);
    return loss;
  }

  ModelParams export_params(const std::string& metadata_json) const override {
    return net_->export_params(metadata_json);
  }

  std::string checkpoint_name() const override { return "checkpoint.pgnc"; }

  void save_checkpoint(const std::string& path, const RunProgress& progress) const override {
    Checkpoint c;
    c.arch = arch_;
    c.settings_json = settings_json_;
    c.progress = progress;
    c.seed = seed_;
    c.norm = net_->normalisation();
    c.parameters.assign(net_->parameters().begin(), net_->parameters().end());
    c.running_statistics.assign(net_->running_statistics().begin(), net_->running_statistics().end());
    c.adam_first.assign(adam_.first_moments().begin(), adam_.first_moments().end());
    c.adam_second.assign(adam_.second_moments().begin(), adam_.second_moments().end());
    native::write_checkpoint(path, c);
  }

  RunProgress load_checkpoint(const std::string& path) override {
    const Checkpoint c = native::read_checkpoint(path);
    if (encode_architecture(c.arch).bytes != encode_architecture(arch_).bytes)
      throw Error(path + ": the checkpoint's architecture differs from this run's (see its settings)");
    if (c.seed != seed_) {
      throw Error(path + ": the checkpoint's run used --seed " + std::to_string(c.seed) +
                  " (shuffling depends on it; resume with the same seed)");
    }
    net_ = make_network(c.arch, c.norm, threads_);  // the checkpoint's normalisation, not this data's
    std::copy(c.parameters.begin(), c.parameters.end(), net_->parameters().begin());
    std::copy(c.running_statistics.begin(), c.running_statistics.end(), net_->running_statistics().begin());
    adam_ = Adam<float>(c.parameters.size());
    std::copy(c.adam_first.begin(), c.adam_first.end(), adam_.first_moments().begin());
    std::copy(c.adam_second.begin(), c.adam_second.end(), adam_.second_moments().begin());
    adam_.set_steps(c.progress.step);
    return c.progress;
  }

 private:
  static constexpr const char* kName = "native-fp32";
  std::string settings_json_;
  Architecture arch_;
  std::uint64_t seed_;
  int threads_;
  double clip_;
  std::unique_ptr<Network<float>> net_;
  Adam<float> adam_;
};

}  // namespace

std::unique_ptr<TrainingBackend> make_native_backend(const TrainSettings& settings, const Normalisation& norm) {
  return std::make_unique<NativeBackend>(settings, norm);
}

}  // namespace pushgn::train
