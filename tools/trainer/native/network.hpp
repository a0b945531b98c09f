// The graph network of docs/model.md trained without LibTorch: the training-mode forward pass
// (batch statistics per process step), the MSE loss and its backward pass through every op,
// written once for any scalar type over a DenseOps (EigenDense<double> is the reference the fp32
// fast path, KernelDense, is tested against; LibTorch autograd checks them both).
//
//   native::Network<float> net(arch, normalisation, std::make_unique<native::KernelDense>(2));
//   net.initialise(seed);
//   double loss = net.train_step(batch);   // gradients now in net.gradients()
//   adam.step(net.parameters(), net.gradients(), lr);
//   write_weights("w.pgnw", net.export_params(metadata));
//
// Parameters live in one flat array, in this order for every MLP (MlpId order) and layer: the
// weight [out x in] row-major, the bias [out], and after a hidden layer with batch norm its
// scale gamma [sets x out] and offset beta [sets x out]. Running statistics (not parameters) sit
// in a second array: mean [sets x out], then variance [sets x out], per batch-normed layer.
// The first core layers are split by input block (edge, sender, receiver, global rows): a block
// gathered by an index is multiplied per source row and then gathered, as the runtime does it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pushgn/model.hpp"
#include "trainer/native/dense_ops.hpp"
#include "trainer/normalisation.hpp"
#include "trainer/push_batch.hpp"

namespace pushgn::train::native {

// Batch-norm constants of torch.nn.BatchNorm1d's defaults, which the torch trainer uses.
inline constexpr double kBatchNormEps = 1e-5;
inline constexpr double kBatchNormMomentum = 0.1;

// Where one linear layer's values are in the parameter and running-statistics arrays.
struct LayerSlots {
  int in = 0, out = 0, sets = 1;
  bool batch_norm = false;  // batch norm (gamma, beta, running statistics) after this layer
  bool relu = false;        // ReLU after it (and after its batch norm)
  std::size_t weight = 0, bias = 0, gamma = 0, beta = 0;  // offsets in parameters()
  std::size_t running_mean = 0, running_var = 0;          // offsets in running_statistics()
};

// Where every layer's values are, and the sizes of the two arrays, for an architecture.
struct ParameterLayout {
  std::array<std::vector<LayerSlots>, kMlpCount> mlps;  // the layers of every MLP, in order
  std::size_t parameters = 0, running_statistics = 0;
};
// The layout of `arch` (validated). Allocates only the slot lists, so it can size a file first.
ParameterLayout parameter_layout(const Architecture& arch);

template <class T>
class Network {
 public:
  // A network of shape `arch` (validated) with the data's normalisation; `ops` does the products.
  Network(const Architecture& arch, const Normalisation& norm, std::unique_ptr<DenseOps<T>> ops);
  ~Network();
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // Initialises as torch.nn.Linear and BatchNorm1d do: weights and biases uniform in
  // +-1/sqrt(fan_in), gamma 1, beta 0, running mean 0 and variance 1; drawn from `seed`.
  void initialise(std::uint64_t seed);
  // Training-mode forward and backward on `batch`: returns the loss, leaves its gradient in
  // gradients() (overwritten) and updates the running statistics. The batch must have >= 2 graphs.
  double train_step(const PushBatch& batch);

  std::span<T> parameters() { return params_; }
  std::span<const T> parameters() const { return params_; }
  std::span<const T> gradients() const { return grads_; }
  std::span<T> running_statistics() { return running_; }
  std::span<const T> running_statistics() const { return running_; }
  // The layers of MLP `id`, in order.
  const std::vector<LayerSlots>& layers(MlpId id) const { return layout_.mlps[id]; }
  const Architecture& architecture() const { return arch_; }
  const Normalisation& normalisation() const { return norm_; }
  // All parameters with batch norm folded per set from the running statistics, as the torch
  // trainer exports them; validated.
  ModelParams export_params(const std::string& metadata_json) const;

 private:
  struct Workspace;
  Architecture arch_;
  Normalisation norm_;
  std::unique_ptr<DenseOps<T>> ops_;
  ParameterLayout layout_;
  std::vector<T> params_, grads_, running_;
  std::unique_ptr<Workspace> ws_;
};

extern template class Network<float>;
extern template class Network<double>;

}  // namespace pushgn::train::native
