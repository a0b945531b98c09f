// Training-mode MLP forward and backward (mlp_tape.hpp).
#include "trainer/native/mlp_tape.hpp"

#include <algorithm>
#include <cmath>

#include "pushgn/types.hpp"

namespace pushgn::train::native {
namespace {

// Element-wise passes run over chunks of this many rows (ops.for_each_chunk). The chunking does
// not depend on the thread count, and column sums are kept per chunk and added in chunk order:
// the same bytes for any number of threads.
constexpr std::size_t kChunkRows = 256;

std::size_t chunk_count(std::size_t rows) { return (rows + kChunkRows - 1) / kChunkRows; }

// sums[c] = sum over rows r of what f(r, sum) adds to sum[c], for c < cols, through per-chunk
// partial sums in `partial`: in T within a chunk (vectorised; 256 terms), in double across chunks.
template <class T, class F>
void column_sums(DenseOps<T>& ops, std::size_t rows, std::size_t cols, std::vector<T>& partial, double* sums, F f) {
  const std::size_t chunks = chunk_count(rows);
  if (partial.size() < chunks * cols) partial.resize(chunks * cols);
  ops.for_each_chunk(chunks, [&](std::size_t k) {
    T* part = partial.data() + k * cols;
    std::fill_n(part, cols, T(0));
    const std::size_t r1 = std::min(rows, (k + 1) * kChunkRows);
    for (std::size_t r = k * kChunkRows; r < r1; ++r) f(r, part);
  });
  std::fill_n(sums, cols, 0.0);
  for (std::size_t k = 0; k < chunks; ++k) {
    const T* part = partial.data() + k * cols;
    for (std::size_t c = 0; c < cols; ++c) sums[c] += double(part[c]);
  }
}

// f(r) for every row r < rows, chunked over the pool.
template <class T, class F>
void for_rows(DenseOps<T>& ops, std::size_t rows, F f) {
  ops.for_each_chunk(chunk_count(rows), [&](std::size_t k) {
    const std::size_t r1 = std::min(rows, (k + 1) * kChunkRows);
    for (std::size_t r = k * kChunkRows; r < r1; ++r) f(r);
  });
}

}  // namespace

template <class T>
void mlp_forward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* running, int set,
                 std::span<const InputBlock<T>> blocks, std::size_t rows, MlpTape<T>& tape, Rows<T>& proj,
                 std::vector<T>& partial) {
  tape.rows = rows;
  tape.layers.resize(slots.size());
  for (std::size_t l = 0; l < slots.size(); ++l) {
    const LayerSlots& s = slots[l];
    LayerTape<T>& t = tape.layers[l];
    const std::size_t in = static_cast<std::size_t>(s.in), out = static_cast<std::size_t>(s.out);
    Rows<T>& pre = s.batch_norm ? t.xhat : t.act;
    pre.shape(rows, out);
    const T* w = params + s.weight;
    const T* b = params + s.bias;
    if (l == 0) {
      // The bias comes with the first block taken row for row (every MLP's first block is); a
      // gathered first block would start from the bias rows instead.
      const bool bias_first = blocks.front().index == nullptr;
      if (!bias_first) {
        for (std::size_t r = 0; r < rows; ++r) std::copy(b, b + out, pre.row(r));
      }
      std::size_t col = 0;
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        const InputBlock<T>& blk = blocks[i];
        const std::size_t width = blk.x->cols;
        if (blk.index != nullptr) {
          proj.shape(blk.x->rows, out);
          ops.forward(blk.x->rows, width, out, blk.x->ptr(), width, w + col, in, nullptr, proj.ptr(), out, false);
          add_gathered(pre, proj, blk.index);
        } else {
          const bool first = i == 0 && bias_first;
          ops.forward(rows, width, out, blk.x->ptr(), width, w + col, in, first ? b : nullptr, pre.ptr(), out, !first);
        }
        col += width;
      }
    } else {
      // Later layers start from the bias rows: the bias as the products' epilogue shift (added
      // last) moved the fp32 gradients 2-3e-3 from LibTorch's fp64 ones on jittered weights
      // (test_native_gradients), against 1e-5 this way.
      for (std::size_t r = 0; r < rows; ++r) std::copy(b, b + out, pre.row(r));
      ops.forward(rows, in, out, tape.layers[l - 1].act.ptr(), in, w, in, nullptr, pre.ptr(), out, true);
    }
    if (s.batch_norm) {
      if (rows < 2) throw Error("native trainer: batch norm needs at least 2 rows per batch");
      const T* gamma = params + s.gamma + static_cast<std::size_t>(set) * out;
      const T* beta = params + s.beta + static_cast<std::size_t>(set) * out;
      T* run_mean = running + s.running_mean + static_cast<std::size_t>(set) * out;
      T* run_var = running + s.running_var + static_cast<std::size_t>(set) * out;
      std::vector<double>& mean = t.sum_a;
      std::vector<double>& var = t.sum_b;
      mean.resize(out);
      var.resize(out);
      column_sums(ops, rows, out, partial, mean.data(), [&](std::size_t r, T* sum) {
        const T* z = pre.row(r);
        for (std::size_t c = 0; c < out; ++c) sum[c] += z[c];
      });
      t.istd.resize(out);
      t.k.resize(out);
      for (std::size_t c = 0; c < out; ++c) {
        mean[c] /= double(rows);
        t.k[c] = T(mean[c]);
      }
      const T* mean_t = t.k.data();
      column_sums(ops, rows, out, partial, var.data(), [&](std::size_t r, T* sum) {
        const T* z = pre.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          const T d = z[c] - mean_t[c];
          sum[c] += d * d;
        }
      });
      for (std::size_t c = 0; c < out; ++c) {
        var[c] /= double(rows);  // biased: what normalises the batch
        t.istd[c] = T(1.0 / std::sqrt(var[c] + kBatchNormEps));
        const double unbiased = var[c] * double(rows) / double(rows - 1);  // what the running estimate tracks
        run_mean[c] = T((1 - kBatchNormMomentum) * double(run_mean[c]) + kBatchNormMomentum * mean[c]);
        run_var[c] = T((1 - kBatchNormMomentum) * double(run_var[c]) + kBatchNormMomentum * unbiased);
      }
      t.act.shape(rows, out);
      const T* istd = t.istd.data();
      const bool relu = s.relu;
      for_rows(ops, rows, [&](std::size_t r) {
        T* xh = pre.row(r);
        T* a = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          xh[c] = (xh[c] - mean_t[c]) * istd[c];
          const T y = gamma[c] * xh[c] + beta[c];
          a[c] = relu ? std::max(y, T(0)) : y;
        }
      });
    } else if (s.relu) {
      for_rows(ops, rows, [&](std::size_t r) {
        T* a = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) a[c] = std::max(a[c], T(0));
      });
    }
  }
}

template <class T>
void mlp_backward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* grads, int set,
                  std::span<const InputBlock<T>> blocks, MlpTape<T>& tape, Rows<T>& scratch, std::vector<T>& partial) {
  const std::size_t rows = tape.rows;
  for (std::size_t l = slots.size(); l-- > 0;) {
    const LayerSlots& s = slots[l];
    LayerTape<T>& t = tape.layers[l];
    const std::size_t in = static_cast<std::size_t>(s.in), out = static_cast<std::size_t>(s.out);
    Rows<T>& d = t.grad;
    if (s.relu) {
      for_rows(ops, rows, [&](std::size_t r) {
        T* dr = d.row(r);
        const T* ar = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) dr[c] = ar[c] > T(0) ? dr[c] : T(0);
      });
    }
    if (s.batch_norm) {
      const T* gamma = params + s.gamma + static_cast<std::size_t>(set) * out;
      T* dgamma = grads + s.gamma + static_cast<std::size_t>(set) * out;
      T* dbeta = grads + s.beta + static_cast<std::size_t>(set) * out;
      std::vector<double>& sums = t.sum_a;  // [sum d | sum d xhat]
      sums.resize(2 * out);
      column_sums(ops, rows, 2 * out, partial, sums.data(), [&](std::size_t r, T* sum) {
        const T* dr = d.row(r);
        const T* xr = t.xhat.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          sum[c] += dr[c];
          sum[out + c] += dr[c] * xr[c];
        }
      });
      std::vector<T>& k = t.k;
      std::vector<T>& mean_d = t.mean_a;
      std::vector<T>& mean_dx = t.mean_b;
      k.resize(out);
      mean_d.resize(out);
      mean_dx.resize(out);
      for (std::size_t c = 0; c < out; ++c) {
        dgamma[c] += T(sums[out + c]);
        dbeta[c] += T(sums[c]);
        k[c] = gamma[c] * t.istd[c];
        mean_d[c] = T(sums[c] / double(rows));
        mean_dx[c] = T(sums[out + c] / double(rows));
      }
      // d(pre-activation) = gamma istd (d - mean(d) - xhat mean(d xhat)).
      for_rows(ops, rows, [&](std::size_t r) {
        T* dr = d.row(r);
        const T* xr = t.xhat.row(r);
        for (std::size_t c = 0; c < out; ++c) dr[c] = k[c] * (dr[c] - mean_d[c] - xr[c] * mean_dx[c]);
      });
    }
    {
      std::vector<double>& db_sum = t.sum_b;
      db_sum.resize(out);
      column_sums(ops, rows, out, partial, db_sum.data(), [&](std::size_t r, T* sum) {
        const T* dr = d.row(r);
        for (std::size_t c = 0; c < out; ++c) sum[c] += dr[c];
      });
      T* db = grads + s.bias;
      for (std::size_t c = 0; c < out; ++c) db[c] += T(db_sum[c]);
    }
    const T* w = params + s.weight;
    T* dw = grads + s.weight;
    if (l > 0) {
      LayerTape<T>& prev = tape.layers[l - 1];
      ops.backward_weight(rows, in, out, d.ptr(), out, prev.act.ptr(), in, dw, in);
      prev.grad.shape(rows, in);
      ops.backward_data(rows, in, out, d.ptr(), out, w, in, prev.grad.ptr(), in, false);
      continue;
    }
    std::size_t col = 0;
    for (const InputBlock<T>& blk : blocks) {
      const std::size_t width = blk.x->cols, src = blk.x->rows;
      const Rows<T>* dy = &d;
      if (blk.index != nullptr) {  // the adjoint of the gather: a scatter-add onto the source rows
        scratch.zero(src, out);
        scatter_add(scratch, d, blk.index);
        dy = &scratch;
      }
      ops.backward_weight(src, width, out, dy->ptr(), out, blk.x->ptr(), width, dw + col, in);
      if (blk.dx != nullptr)
        ops.backward_data(src, width, out, dy->ptr(), out, w + col, in, blk.dx->ptr(), width, true);
      col += width;
    }
  }
}

template void mlp_forward<float>(DenseOps<float>&, const std::vector<LayerSlots>&, const float*, float*, int,
                                 std::span<const InputBlock<float>>, std::size_t, MlpTape<float>&, Rows<float>&,
                                 std::vector<float>&);
template void mlp_forward<double>(DenseOps<double>&, const std::vector<LayerSlots>&, const double*, double*, int,
                                  std::span<const InputBlock<double>>, std::size_t, MlpTape<double>&, Rows<double>&,
                                  std::vector<double>&);
template void mlp_backward<float>(DenseOps<float>&, const std::vector<LayerSlots>&, const float*, float*, int,
                                  std::span<const InputBlock<float>>, MlpTape<float>&, Rows<float>&,
                                  std::vector<float>&);
template void mlp_backward<double>(DenseOps<double>&, const std::vector<LayerSlots>&, const double*, double*, int,
                                   std::span<const InputBlock<double>>, MlpTape<double>&, Rows<double>&,
                                   std::vector<double>&);

}  // namespace pushgn::train::native
