// The dense products of training on the micro-kernels: pack the right-hand operand, tile the rows.
#include "trainer/native/kernel_dense.hpp"

#include <algorithm>

#include "pushgn/kernels/pack.hpp"

namespace pushgn::train::native {
namespace {

// Below this many multiply-adds a product runs on one thread (a fork costs more than it saves).
constexpr std::size_t kParallelWork = 1u << 16;
// Element-wise passes of fewer chunks than this run on one thread.
constexpr std::size_t kParallelChunks = 4;
// Rows of dy and x per block of the weight gradient: a block of both stays in L2 (96 + 128
// columns: 460 KB) while every tile of dW reads it.
constexpr std::size_t kBlockRows = 512;

}  // namespace

KernelDense::KernelDense(int threads, const kernels::KernelTable& kernels)
    : kt_(kernels), pool_(threads < 1 ? 1 : threads) {}

float* KernelDense::packed(std::size_t k, std::size_t n) {
  const std::size_t size = kernels::packed_gemm_size(k, n, static_cast<std::size_t>(kt_.f32_gemm_nr), 1);
  if (packed_.size() < size) packed_.resize(size);
  return packed_.data();
}

void KernelDense::product(std::size_t rows, std::size_t n, std::size_t k, const float* a, std::size_t lda, float* c,
                          std::size_t ldc, bool accumulate, const float* shift) {
  struct Job {
    const kernels::KernelTable* kt;
    std::size_t rows, n, k, lda, ldc, tiles_per_task;
    const float *a, *w, *shift;
    float* c;
    bool accumulate;
  };
  const std::size_t mr = static_cast<std::size_t>(kt_.f32_gemm_mr);
  const std::size_t tiles = (rows + mr - 1) / mr;
  const int threads = rows * n * k >= kParallelWork ? pool_.threads() : 1;
  // Two tasks per thread: a thread slowed by other work costs half a share, not a whole one.
  const std::size_t tasks = std::min<std::size_t>(tiles, static_cast<std::size_t>(2 * threads));
  Job job{&kt_, rows, n, k, lda, ldc, (tiles + tasks - 1) / tasks, a, packed_.data(), shift, c, accumulate};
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
          ep.shift = j.shift;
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
                          const float* w, std::size_t ldw, const float* bias, float* y, std::size_t ldy,
                          bool accumulate) {
  if (rows == 0) return;
  // B = W^T [in x out]: W as stored is the [n x k] layout pack_f32_gemm takes.
  kernels::pack_f32_gemm(in, out, static_cast<std::size_t>(kt_.f32_gemm_nr), w, ldw, packed(in, out));
  // The epilogue reads its shift in whole tiles: a bias of a width that is not a multiple of NR
  // is padded in bias_ first.
  const std::size_t nr = static_cast<std::size_t>(kt_.f32_gemm_nr), padded = (out + nr - 1) / nr * nr;
  if (bias != nullptr && padded != out) {
    if (bias_.size() < padded) bias_.resize(padded);
    std::copy_n(bias, out, bias_.data());
    std::fill(bias_.begin() + static_cast<std::ptrdiff_t>(out), bias_.begin() + static_cast<std::ptrdiff_t>(padded),
              0.0f);
    bias = bias_.data();
  }
  product(rows, out, in, x, ldx, y, ldy, accumulate, bias);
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
  // dW [out x in] += dy^T x by the k-major kernel, straight from dy and x. Tiles of dW are split
  // over the tasks; every task runs through k in blocks of kBlockRows rows, so that the block of
  // dy and x its tiles share stays in cache. Each element is one task's, summed block by block in
  // ascending k: the same bytes for any thread count.
  struct Job {
    const kernels::KernelTable* kt;
    std::size_t rows, in, out, lddy, ldx, lddw, n_tiles, tiles, tasks;
    const float *dy, *x;
    float* dw;
  };
  const std::size_t mr = static_cast<std::size_t>(kt_.f32_gemm_tn_mr),
                    nr = static_cast<std::size_t>(kt_.f32_gemm_tn_nr);
  const std::size_t n_tiles = (in + nr - 1) / nr, tiles = (out + mr - 1) / mr * n_tiles;
  const int threads = rows * in * out >= kParallelWork ? pool_.threads() : 1;
  const std::size_t tasks = std::min<std::size_t>(tiles, static_cast<std::size_t>(2 * threads));
  Job job{&kt_, rows, in, out, lddy, ldx, lddw, n_tiles, tiles, tasks, dy, x, dw};
  pool_.run(
      static_cast<int>(tasks), threads,
      [](void* context, int task, int) {
        const Job& j = *static_cast<const Job*>(context);
        const std::size_t mr = static_cast<std::size_t>(j.kt->f32_gemm_tn_mr);
        const std::size_t nr = static_cast<std::size_t>(j.kt->f32_gemm_tn_nr);
        const std::size_t t0 = static_cast<std::size_t>(task) * j.tiles / j.tasks;
        const std::size_t t1 = static_cast<std::size_t>(task + 1) * j.tiles / j.tasks;
        for (std::size_t k0 = 0; k0 < j.rows; k0 += kBlockRows) {
          const std::size_t kc = std::min(kBlockRows, j.rows - k0);
          for (std::size_t t = t0; t < t1; ++t) {
            const std::size_t m0 = t / j.n_tiles * mr, n0 = t % j.n_tiles * nr;
            j.kt->f32_gemm_tn(std::min(mr, j.out - m0), std::min(nr, j.in - n0), kc, j.dy + k0 * j.lddy + m0, j.lddy,
                              j.x + k0 * j.ldx + n0, j.ldx, j.dw + m0 * j.lddw + n0, j.lddw, true);
          }
        }
      },
      &job);
}

}  // namespace pushgn::train::native
