// The dense products of training on the micro-kernels: pack the right-hand operand, tile the rows.
#include "native/kernel_dense.hpp"

#include <algorithm>

#include "pushgn/kernels/pack.hpp"

namespace pushgn::train::native {
namespace {

// Below this many multiply-adds a product runs on one thread (a fork costs more than it saves).
constexpr std::size_t kParallelWork = 1u << 16;
// Element-wise passes of fewer chunks than this run on one thread.
constexpr std::size_t kParallelChunks = 4;

}  // namespace

KernelDense::KernelDense(int threads, const kernels::KernelTable& kernels)
    : kt_(kernels), pool_(threads < 1 ? 1 : threads) {}

float* KernelDense::packed(std::size_t k, std::size_t n) {
  const std::size_t size = kernels::packed_gemm_size(k, n, static_cast<std::size_t>(kt_.f32_gemm_nr), 1);
  if (packed_.size() < size) packed_.resize(size);
  return packed_.data();
}

void KernelDense::product(std::size_t rows, std::size_t n, std::size_t k, const float* a, std::size_t lda, float* c,
                          std::size_t ldc, bool accumulate) {
  struct Job {
    const kernels::KernelTable* kt;
    std::size_t rows, n, k, lda, ldc, tiles_per_task;
    const float *a, *w;
    float* c;
    bool accumulate;
  };
  const std::size_t mr = static_cast<std::size_t>(kt_.f32_gemm_mr);
  const std::size_t tiles = (rows + mr - 1) / mr;
  const int threads = rows * n * k >= kParallelWork ? pool_.threads() : 1;
  // Two tasks per thread: a thread slowed by other work costs half a share, not a whole one.
  const std::size_t tasks = std::min<std::size_t>(tiles, static_cast<std::size_t>(2 * threads));
  Job job{&kt_, rows, n, k, lda, ldc, (tiles + tasks - 1) / tasks, a, packed_.data(), c, accumulate};
  pool_.run(
      static_cast<int>((tiles + job.tiles_per_task - 1) / job.tiles_per_task), threads,
      [](void* context, int task, int) {
        const Job& j = *static_cast<const Job*>(context);
        const std::size_t mr = static_cast<std::size_t>(j.kt->f32_gemm_mr);
        const std::size_t first = static_cast<std::size_t>(task) * j.tiles_per_task * mr;
        const std::size_t last = std::min(j.rows, first + j.tiles_per_task * mr);
        for (std::size_t m = first; m < last; m += mr) {
          const std::size_t count = last - m < mr ? last - m : mr;
          kernels::GemmEpilogue ep;
          if (j.accumulate) {
            ep.init = j.c + m * j.ldc;
            ep.init_stride = j.ldc;
          }
          (count == 1 ? j.kt->f32_gemm_one_row : j.kt->f32_gemm)(count, j.n, j.k, j.a + m * j.lda, j.lda, j.w,
                                                                 j.c + m * j.ldc, j.ldc, ep);
        }
      },
      &job);
}

void KernelDense::forward(std::size_t rows, std::size_t in, std::size_t out, const float* x, std::size_t ldx,
                          const float* w, std::size_t ldw, float* y, std::size_t ldy, bool accumulate) {
  if (rows == 0) return;
  // B = W^T [in x out]: W as stored is the [n x k] layout pack_f32_gemm takes.
  kernels::pack_f32_gemm(in, out, static_cast<std::size_t>(kt_.f32_gemm_nr), w, ldw, packed(in, out));
  product(rows, out, in, x, ldx, y, ldy, accumulate);
}

void KernelDense::for_each_chunk(std::size_t chunks, ChunkFn body) {
  if (chunks == 0) return;
  // Waking the pool costs tens of microseconds: small passes run on the calling thread.
  const int threads = chunks >= kParallelChunks ? pool_.threads() : 1;
  if (threads == 1) {
    for (std::size_t c = 0; c < chunks; ++c) body(c);
    return;
  }
  pool_.run(
      static_cast<int>(chunks), threads,
      [](void* context, int chunk, int) { (*static_cast<const ChunkFn*>(context))(static_cast<std::size_t>(chunk)); },
      &body);
}

void KernelDense::pack_rows(std::size_t k, std::size_t n, const float* b, std::size_t ldb) {
  const std::size_t nr = static_cast<std::size_t>(kt_.f32_gemm_nr);
  float* dst = packed(k, n);
  const std::size_t panels = (n + nr - 1) / nr;
  if (k * n < kParallelWork / 4 || panels < 2) {
    kernels::pack_f32_gemm_rows(k, n, nr, b, ldb, dst);
    return;
  }
  // Panel p (columns [p nr, p nr + nr)) lies at dst + p nr k: panels pack independently.
  for_each_chunk(panels, [&](std::size_t p) {
    const std::size_t c0 = p * nr;
    kernels::pack_f32_gemm_rows(k, std::min(nr, n - c0), nr, b + c0, ldb, dst + c0 * k);
  });
}

void KernelDense::backward_data(std::size_t rows, std::size_t in, std::size_t out, const float* dy, std::size_t lddy,
                                const float* w, std::size_t ldw, float* dx, std::size_t lddx, bool accumulate) {
  if (rows == 0) return;
  // B = W [out x in], stored by rows.
  pack_rows(out, in, w, ldw);
  product(rows, in, out, dy, lddy, dx, lddx, accumulate);
}

void KernelDense::backward_weight(std::size_t rows, std::size_t in, std::size_t out, const float* dy, std::size_t lddy,
                                  const float* x, std::size_t ldx, float* dw, std::size_t lddw) {
  if (rows == 0) return;
  // dW [out x in] = A B with A = dy^T [out x rows] (transposed here) and B = x [rows x in].
  if (transposed_.size() < out * rows) transposed_.resize(out * rows);
  float* a = transposed_.data();
  // Blocks of kTransposeRows rows: each block reads its rows of dy once and writes a strip of
  // every column of dy^T; blocks write disjoint memory.
  constexpr std::size_t kTransposeRows = 256;
  for_each_chunk((rows + kTransposeRows - 1) / kTransposeRows, [&](std::size_t block) {
    const std::size_t r0 = block * kTransposeRows, r1 = std::min(rows, r0 + kTransposeRows);
    for (std::size_t o0 = 0; o0 < out; o0 += 16) {
      const std::size_t o1 = std::min(out, o0 + 16);
      for (std::size_t r = r0; r < r1; ++r) {
        const float* src = dy + r * lddy;
        for (std::size_t o = o0; o < o1; ++o) a[o * rows + r] = src[o];
      }
    }
  });
  pack_rows(rows, in, x, ldx);
  product(out, in, rows, a, rows, dw, lddw, true);
}

}  // namespace pushgn::train::native
