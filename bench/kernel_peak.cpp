// FMA peak microbenchmark (see kernel_peak.hpp). Each loop keeps 24 independent accumulator
// chains (more than latency x throughput on current cores, bf16 dot products included) with distinct start values, so
// the compiler can neither merge nor fold them.
#include "kernel_peak.hpp"

#if PUSHGN_KERNELS_X86
#include <immintrin.h>
#endif

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "pushgn/kernels/isa.hpp"

namespace pushgn::bench {
namespace {

constexpr long kBlock = 1 << 16;  // iterations between clock reads

using Clock = std::chrono::steady_clock;

#if PUSHGN_KERNELS_X86

// Runs `blocks` blocks of kBlock iterations over all chains; returns their sum to keep them alive.
__attribute__((target("avx512f,fma"))) float fp32_avx512(long blocks) {
  __m512 a[24];
  for (int j = 0; j < 24; ++j) a[j] = _mm512_set1_ps(1.0f + 0.01f * j);
  const __m512 b = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-6f);
  for (long i = 0; i < blocks * kBlock; ++i) {
#pragma GCC unroll 24
    for (int j = 0; j < 24; ++j) a[j] = _mm512_fmadd_ps(a[j], b, c);
  }
  __m512 s = a[0];
  for (int j = 1; j < 24; ++j) s = _mm512_add_ps(s, a[j]);
  alignas(64) float v[16];
  _mm512_store_ps(v, s);
  return v[0] + v[15];
}

__attribute__((target("avx2,fma"))) float fp32_avx2(long blocks) {
  __m256 a[12];
  for (int j = 0; j < 12; ++j) a[j] = _mm256_set1_ps(1.0f + 0.01f * j);
  const __m256 b = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-6f);
  for (long i = 0; i < blocks * kBlock; ++i) {
#pragma GCC unroll 12
    for (int j = 0; j < 12; ++j) a[j] = _mm256_fmadd_ps(a[j], b, c);
  }
  __m256 s = a[0];
  for (int j = 1; j < 12; ++j) s = _mm256_add_ps(s, a[j]);
  alignas(32) float v[8];
  _mm256_store_ps(v, s);
  return v[0] + v[7];
}

__attribute__((target("avx512f,avx512bf16"))) float bf16_avx512(long blocks) {
  __m512 a[24];
  for (int j = 0; j < 24; ++j) a[j] = _mm512_set1_ps(1.0f + 0.01f * j);
  const __m512bh b = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.5f), _mm512_set1_ps(0.25f));
  const __m512bh c = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-3f), _mm512_set1_ps(-1e-3f));
  for (long i = 0; i < blocks * kBlock; ++i) {
#pragma GCC unroll 24
    for (int j = 0; j < 24; ++j) a[j] = _mm512_dpbf16_ps(a[j], b, c);
  }
  __m512 s = a[0];
  for (int j = 1; j < 24; ++j) s = _mm512_add_ps(s, a[j]);
  alignas(64) float v[16];
  _mm512_store_ps(v, s);
  return v[0] + v[15];
}

// GFLOP/s of `threads` threads each running `kernel` for about `seconds`.
double rate(float (*kernel)(long), double flops_per_iteration, int threads, double seconds, bool cpu_clock) {
  // Calibrate blocks per run on one thread.
  const auto t0 = Clock::now();
  volatile float sink = kernel(4);
  const double per_block = std::chrono::duration<double>(Clock::now() - t0).count() / 4;
  const long blocks = std::max(1L, static_cast<long>(seconds / std::max(per_block, 1e-9)));
  std::atomic<int> ready{0};
  std::vector<double> elapsed(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      ready.fetch_add(1);
      while (ready.load() < threads) {
      }
      const auto s = Clock::now();
      const double c = thread_cpu_seconds();
      volatile float r = kernel(blocks);
      (void)r;
      elapsed[t] = cpu_clock ? thread_cpu_seconds() - c : std::chrono::duration<double>(Clock::now() - s).count();
    });
  }
  for (std::thread& t : pool) t.join();
  (void)sink;
  double total = 0;
  for (double e : elapsed) total += blocks * kBlock * flops_per_iteration / e;
  return total * 1e-9;
}

#endif

}  // namespace

double fma_gflops(bool bf16, int threads, double seconds, bool cpu_clock) {
#if PUSHGN_KERNELS_X86
  const kernels::Isa isa = kernels::best_isa();
  if (bf16) return isa >= kernels::Isa::avx512bf16 ? rate(bf16_avx512, 24 * 64.0, threads, seconds, cpu_clock) : 0.0;
  if (isa >= kernels::Isa::avx512) return rate(fp32_avx512, 24 * 32.0, threads, seconds, cpu_clock);
  if (isa >= kernels::Isa::avx2) return rate(fp32_avx2, 12 * 16.0, threads, seconds, cpu_clock);
#else
  (void)bf16, (void)threads, (void)seconds, (void)cpu_clock;
#endif
  return 0.0;
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const char* fma_instruction() {
#if PUSHGN_KERNELS_X86
  if (kernels::best_isa() >= kernels::Isa::avx512) return "vfmadd231ps zmm";
  if (kernels::best_isa() >= kernels::Isa::avx2) return "vfmadd231ps ymm";
#endif
  return "none";
}

}  // namespace pushgn::bench
