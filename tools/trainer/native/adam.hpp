// Adam with bias correction and global gradient-norm clipping, as torch.optim.Adam (weight decay
// 0) and torch.nn.utils.clip_grad_norm_ compute them, over one flat parameter array.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace pushgn::train::native {

struct AdamSettings {
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};

template <class T>
class Adam {
 public:
  // Moments for `size` parameters, all zero; no step taken yet.
  explicit Adam(std::size_t size, AdamSettings settings = {});
  // One update of `params` with gradients `grads` at learning rate `lr`. With clip_norm > 0 the
  // gradients count as rescaled to that global L2 norm when theirs is larger. Returns the
  // gradients' global L2 norm before clipping.
  double step(std::span<T> params, std::span<const T> grads, double lr, double clip_norm = 0);

  std::int64_t steps() const { return steps_; }
  // The moment estimates (for checkpoints): first, then second, one per parameter.
  std::span<T> first_moments() { return m_; }
  std::span<T> second_moments() { return v_; }
  std::span<const T> first_moments() const { return m_; }
  std::span<const T> second_moments() const { return v_; }
  // Sets the number of steps taken (restoring a checkpoint).
  void set_steps(std::int64_t steps) { steps_ = steps; }

 private:
  AdamSettings s_;
  std::vector<T> m_, v_;
  std::int64_t steps_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace pushgn::train::native
