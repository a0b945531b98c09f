// The three products of a dense layer in training, on row-major matrices (strides in elements):
//   forward          y  (+)= x W^T + b  x [rows x in], W [out x in], b [out], y [rows x out]
//   backward_data    dx (+)= dy W       dy [rows x out], dx [rows x in]
//   backward_weight  dW  += dy^T x      dW [out x in]
// The network (network.hpp) is written once against this interface; EigenDense is the plain
// reference for any scalar type, KernelDense the fp32 fast path on pushgn's micro-kernels.
#pragma once

#include <cstddef>
#include <type_traits>

namespace pushgn::train::native {

// A non-owning reference to a callable body(chunk): unlike std::function it never allocates, so a
// training step stays allocation-free. The callable must outlive the call it is passed to.
class ChunkFn {
 public:
  template <class F>
  requires(!std::is_same_v<std::decay_t<F>, ChunkFn>)
      ChunkFn(const F& f)  // NOLINT(google-explicit-constructor): lambdas convert implicitly
      : object_(&f), call_([](const void* object, std::size_t chunk) { (*static_cast<const F*>(object))(chunk); }) {}
  void operator()(std::size_t chunk) const { call_(object_, chunk); }

 private:
  const void* object_;
  void (*call_)(const void*, std::size_t);
};

template <class T>
class DenseOps {
 public:
  virtual ~DenseOps() = default;
  // y = x W^T + b, or y += x W^T + b when `accumulate`; bias b may be null (no bias).
  virtual void forward(std::size_t rows, std::size_t in, std::size_t out, const T* x, std::size_t ldx, const T* w,
                       std::size_t ldw, const T* bias, T* y, std::size_t ldy, bool accumulate) = 0;
  // dx = dy W, or dx += dy W when `accumulate`.
  virtual void backward_data(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy,
                             const T* w, std::size_t ldw, T* dx, std::size_t lddx, bool accumulate) = 0;
  // dW += dy^T x.
  virtual void backward_weight(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy,
                               const T* x, std::size_t ldx, T* dw, std::size_t lddw) = 0;
  // Runs body(c) for every chunk c in [0, chunks), in any order and possibly in parallel: the
  // element-wise passes between products. Bodies must write disjoint memory; a reduction keeps
  // one partial result per chunk and adds them in chunk order afterwards, so that the result does
  // not depend on the thread count. The default runs them in order on the calling thread.
  virtual void for_each_chunk(std::size_t chunks, ChunkFn body) {
    for (std::size_t c = 0; c < chunks; ++c) body(c);
  }
};

}  // namespace pushgn::train::native
