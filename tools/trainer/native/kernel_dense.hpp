// DenseOps<float> on pushgn's GEMM micro-kernels (the best the CPU supports), row tiles split over
// a thread pool. Every product is tiled by output rows and each row's sum runs in ascending k
// (kernels/gemm.hpp), so results do not depend on the thread count. Weights are packed per call
// into a buffer that grows to the largest product seen and is then reused (no allocation once
// warm); the weight gradient reads its operands unpacked (f32_gemm_tn).
#pragma once

#include <vector>

#include "pushgn/kernels/table.hpp"
#include "pushgn/kernels/thread_pool.hpp"
#include "trainer/native/dense_ops.hpp"

namespace pushgn::train::native {

class KernelDense final : public DenseOps<float> {
 public:
  // threads >= 1; `kernels`: the micro-kernels to use (default: the best this CPU supports).
  explicit KernelDense(int threads, const kernels::KernelTable& kernels = kernels::best_kernel_table());
  void forward(std::size_t rows, std::size_t in, std::size_t out, const float* x, std::size_t ldx, const float* w,
               std::size_t ldw, const float* bias, float* y, std::size_t ldy, bool accumulate) override;
  void backward_data(std::size_t rows, std::size_t in, std::size_t out, const float* dy, std::size_t lddy,
                     const float* w, std::size_t ldw, float* dx, std::size_t lddx, bool accumulate) override;
  void backward_weight(std::size_t rows, std::size_t in, std::size_t out, const float* dy, std::size_t lddy,
                       const float* x, std::size_t ldx, float* dw, std::size_t lddw) override;
  void for_each_chunk(std::size_t chunks, ChunkFn body) override;

 private:
  // c[rows x n] (+)= a[rows x k] B (+ shift, per column, when not null) with B packed in packed_.
  void product(std::size_t rows, std::size_t n, std::size_t k, const float* a, std::size_t lda, float* c,
               std::size_t ldc, bool accumulate, const float* shift = nullptr);
  float* packed(std::size_t k, std::size_t n);
  // pack_f32_gemm_rows of b [k x n] into packed(k, n), column panels split over the pool.
  void pack_rows(std::size_t k, std::size_t n, const float* b, std::size_t ldb);

  const kernels::KernelTable& kt_;
  kernels::ThreadPool pool_;
  std::vector<float> packed_, bias_;
};

}  // namespace pushgn::train::native
