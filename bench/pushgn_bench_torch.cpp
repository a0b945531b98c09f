// LibTorch peer (see pushgn_bench_torch.hpp).
#include "pushgn_bench_torch.hpp"

#include <torch/torch.h>
#include <torch/version.h>

#include "trainer/torch_model.hpp"

namespace pushgn::bench {

struct TorchPeer::Impl {
  explicit Impl(const ModelParams& p) : net(p) {}
  train::FoldedGraphNetwork net;
  train::GraphTensors input;
  torch::Tensor nodes;
};

TorchPeer::TorchPeer(const ModelParams& params) : impl_(std::make_unique<Impl>(params)) {}
TorchPeer::~TorchPeer() = default;

void TorchPeer::set_threads(int threads) { torch::set_num_threads(threads); }

void TorchPeer::prepare(const GraphBatch& batch) { impl_->input = train::to_tensors(batch); }

void TorchPeer::run() {
  c10::InferenceMode guard;
  impl_->nodes = impl_->net.predict(impl_->input).nodes;
}

void TorchPeer::release() {
  impl_->input = train::GraphTensors{};
  impl_->nodes = torch::Tensor();
}

std::vector<float> TorchPeer::last_nodes() const {
  const torch::Tensor t = impl_->nodes.contiguous();
  return std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
}

const char* TorchPeer::version() { return TORCH_VERSION; }

}  // namespace pushgn::bench
