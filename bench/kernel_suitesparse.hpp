// Receiver sums through SuiteSparse: the sparse receiver-incidence matrix A (nodes x edges,
// A[r][k] = 1 when edge k ends at r) times the edge features. CHOLMOD and CXSparse compute in
// double on column-major data, so features are converted on the way in and out. Used as the
// independent reference for the aggregation kernels in tests and as a benchmark peer; never
// linked into the runtime.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace pushgn::bench {

class SuiteSparseIncidence {
 public:
  // The incidence matrix of `receivers` (one per edge, each in [0, nodes)).
  SuiteSparseIncidence(int nodes, const std::vector<std::int32_t>& receivers);
  ~SuiteSparseIncidence();
  SuiteSparseIncidence(const SuiteSparseIncidence&) = delete;
  SuiteSparseIncidence& operator=(const SuiteSparseIncidence&) = delete;

  // out[r] = sum of src rows k with receiver r ([edges x cols] at src_stride, [nodes x cols] at
  // out_stride), with cholmod_sdmult.
  void sum_cholmod(const float* src, std::size_t src_stride, std::size_t cols, float* out, std::size_t out_stride);
  // The same with cs_gaxpy, one column at a time.
  void sum_cxsparse(const float* src, std::size_t src_stride, std::size_t cols, float* out, std::size_t out_stride);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgn::bench
