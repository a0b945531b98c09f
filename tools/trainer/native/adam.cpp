// Adam, element by element in a fixed order (deterministic whatever the thread count).
#include "trainer/native/adam.hpp"

#include <algorithm>
#include <cmath>

#include "pushgn/types.hpp"

namespace pushgn::train::native {

template <class T>
Adam<T>::Adam(std::size_t size, AdamSettings settings) : s_(settings), m_(size, T(0)), v_(size, T(0)) {}

template <class T>
double Adam<T>::step(std::span<T> params, std::span<const T> grads, double lr, double clip_norm) {
  if (params.size() != m_.size() || grads.size() != m_.size())
    throw Error("adam: " + std::to_string(params.size()) + " parameters and " + std::to_string(grads.size()) +
                " gradients for an optimiser of " + std::to_string(m_.size()));
  double sum_sq = 0;
  for (T g : grads) sum_sq += double(g) * double(g);
  const double norm = std::sqrt(sum_sq);
  // torch: clip_coef = max_norm / (total_norm + 1e-6), clamped at 1.
  const T scale = clip_norm > 0 ? T(std::min(1.0, clip_norm / (norm + 1e-6))) : T(1);
  ++steps_;
  const double bc1 = 1 - std::pow(s_.beta1, double(steps_));
  const double bc2_sqrt = std::sqrt(1 - std::pow(s_.beta2, double(steps_)));
  const T b1 = T(s_.beta1), b2 = T(s_.beta2), step_size = T(lr / bc1), c2 = T(bc2_sqrt), eps = T(s_.eps);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const T g = grads[i] * scale;
    m_[i] = b1 * m_[i] + (T(1) - b1) * g;
    v_[i] = b2 * v_[i] + (T(1) - b2) * g * g;
    params[i] -= step_size * m_[i] / (std::sqrt(v_[i]) / c2 + eps);
  }
  return norm;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace pushgn::train::native
