// SuiteSparse receiver sums (see kernel_suitesparse.hpp).
#include "kernel_suitesparse.hpp"

#include <cholmod.h>
#include <cs.h>

#include <algorithm>
#include <stdexcept>

namespace pushgn::bench {
namespace {

// A column-major double matrix over existing memory.
cholmod_dense dense_view(double* data, std::size_t rows, std::size_t cols) {
  cholmod_dense d{};
  d.nrow = d.d = rows;
  d.ncol = cols;
  d.nzmax = rows * cols;
  d.x = data;
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace

struct SuiteSparseIncidence::Impl {
  int nodes = 0, edges = 0;
  cholmod_common common;
  cholmod_sparse* a = nullptr;  // CHOLMOD copy of the incidence matrix
  cs_di* c = nullptr;           // CXSparse copy
  std::vector<double> x, y;     // column-major edge features and sums
};

SuiteSparseIncidence::SuiteSparseIncidence(int nodes, const std::vector<std::int32_t>& receivers)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.nodes = nodes;
  m.edges = static_cast<int>(receivers.size());
  cholmod_start(&m.common);
  // Column k holds a single 1 in row receivers[k]: already compressed-column form.
  m.a = cholmod_allocate_sparse(nodes, m.edges, m.edges, 1, 1, 0, CHOLMOD_REAL, &m.common);
  cs_di* triplet = cs_di_spalloc(nodes, m.edges, m.edges, 1, 1);
  if (m.a == nullptr || triplet == nullptr) throw std::runtime_error("SuiteSparse: out of memory");
  auto* p = static_cast<int*>(m.a->p);
  auto* i = static_cast<int*>(m.a->i);
  auto* v = static_cast<double*>(m.a->x);
  for (int k = 0; k < m.edges; ++k) {
    p[k] = k;
    i[k] = receivers[k];
    v[k] = 1.0;
    cs_di_entry(triplet, receivers[k], k, 1.0);
  }
  p[m.edges] = m.edges;
  m.c = cs_di_compress(triplet);
  cs_di_spfree(triplet);
  if (m.c == nullptr) throw std::runtime_error("SuiteSparse: out of memory");
}

SuiteSparseIncidence::~SuiteSparseIncidence() {
  cholmod_free_sparse(&impl_->a, &impl_->common);
  cholmod_finish(&impl_->common);
  cs_di_spfree(impl_->c);
}

void SuiteSparseIncidence::sum_cholmod(const float* src, std::size_t src_stride, std::size_t cols, float* out,
                                       std::size_t out_stride) {
  Impl& m = *impl_;
  // At least one element each: CHOLMOD rejects a dense matrix without storage, even when empty.
  m.x.resize(std::max<std::size_t>(static_cast<std::size_t>(m.edges) * cols, 1));
  m.y.assign(std::max<std::size_t>(static_cast<std::size_t>(m.nodes) * cols, 1), 0.0);
  for (std::size_t k = 0; k < static_cast<std::size_t>(m.edges); ++k) {
    for (std::size_t c = 0; c < cols; ++c) m.x[c * m.edges + k] = src[k * src_stride + c];
  }
  cholmod_dense x = dense_view(m.x.data(), m.edges, cols), y = dense_view(m.y.data(), m.nodes, cols);
  double one[2] = {1, 0}, zero[2] = {0, 0};
  if (!cholmod_sdmult(m.a, 0, one, zero, &x, &y, &m.common)) throw std::runtime_error("cholmod_sdmult failed");
  for (std::size_t r = 0; r < static_cast<std::size_t>(m.nodes); ++r) {
    for (std::size_t c = 0; c < cols; ++c) out[r * out_stride + c] = static_cast<float>(m.y[c * m.nodes + r]);
  }
}

void SuiteSparseIncidence::sum_cxsparse(const float* src, std::size_t src_stride, std::size_t cols, float* out,
                                        std::size_t out_stride) {
  Impl& m = *impl_;
  m.x.resize(static_cast<std::size_t>(m.edges));
  m.y.resize(static_cast<std::size_t>(m.nodes));
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(m.edges); ++k) m.x[k] = src[k * src_stride + c];
    std::fill(m.y.begin(), m.y.end(), 0.0);
    if (!cs_di_gaxpy(m.c, m.x.data(), m.y.data())) throw std::runtime_error("cs_gaxpy failed");
    for (std::size_t r = 0; r < static_cast<std::size_t>(m.nodes); ++r)
      out[r * out_stride + c] = static_cast<float>(m.y[r]);
  }
}

}  // namespace pushgn::bench
