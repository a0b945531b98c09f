// The int8 GEMM micro-kernels (uint8 activations, int8 weights, int32 sums) and their weight
// packing: against a double loop over the dequantised operands, integer sums exactly, and every
// kernel on this CPU bit for bit against the portable one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pushgn/kernels/cpu_features.hpp"
#include "pushgn/kernels/gemm.hpp"
#include "pushgn/kernels/pack.hpp"
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

struct Kernel {
  const char* name;
  U8S8GemmFn fn;
  std::size_t mr, nr;
};

// The portable kernel, and the SIMD ones this CPU runs.
std::vector<Kernel> int8_kernels() {
  std::vector<Kernel> out{{"u8s8_gemm_4x8__scalar", u8s8_gemm_4x8__scalar, 4, 8}};
#if PUSHGN_KERNELS_X86
  if (cpu_has(kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl | kCpuAvx512vnni))
    out.push_back({"u8s8_gemm_8x32__avx512vnni", u8s8_gemm_8x32__avx512vnni, 8, 32});
#endif
  return out;
}

std::vector<float> uniform(std::size_t n, float lo, float hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

// One problem: K x N weights (quantised), mr rows of uint8 inputs with zero point z.
struct Problem {
  std::size_t mr = 0, k = 0, n = 0, kc = 0, lda = 0, ldc = 0;
  std::int32_t z = 0;
  std::vector<std::uint8_t> a;
  std::vector<float> w;  // [n x k]
  std::vector<std::int8_t> packed;
  std::vector<float> wscale, dequant, start, scale, shift, row_scale;
  std::vector<std::int32_t> colsum, zero_sum;
  float sa = 0.0f;
};

Problem make_problem(std::size_t mr, std::size_t k, std::size_t n, std::size_t nr, std::int32_t z,
                     std::mt19937_64& rng) {
  Problem p;
  p.mr = mr, p.k = k, p.n = n, p.kc = packed_k(k, 4), p.lda = p.kc + 8, p.ldc = n + 3, p.z = z;
  p.a.resize(mr * p.lda);
  for (auto& x : p.a) x = static_cast<std::uint8_t>(rng() % 256);
  p.w = uniform(n * k, -0.5f, 0.5f, rng);
  const std::size_t np = packed_n(n, nr);
  p.packed.resize(packed_gemm_size(k, n, nr, 4));
  p.wscale.resize(np);
  p.colsum.resize(np);
  pack_s8_gemm(k, n, nr, p.w.data(), k, p.packed.data(), p.wscale.data(), p.colsum.data());
  p.sa = 0.02f;
  for (std::size_t j = 0; j < np; ++j) {
    p.dequant.push_back(p.sa * p.wscale[j]);
    p.zero_sum.push_back(-z * p.colsum[j]);
  }
  p.start = uniform(mr * p.ldc, -1.0f, 1.0f, rng);
  p.row_scale = uniform(mr, 0.5f, 1.5f, rng);
  p.scale = uniform(np, 0.5f, 1.5f, rng);
  p.shift = uniform(np, -0.5f, 0.5f, rng);
  return p;
}

// The quantised weight the kernels multiply by, recomputed from w and the scale.
int quantised(const Problem& p, std::size_t j, std::size_t i) {
  return static_cast<int>(std::clamp(std::nearbyint(p.w[j * p.k + i] / p.wscale[j]), -127.0f, 127.0f));
}

GemmEpilogue epilogue(const Problem& p, bool init, bool relu) {
  GemmEpilogue ep;
  ep.scale = p.scale.data();
  ep.shift = p.shift.data();
  ep.relu = relu;
  if (init) {
    ep.init = p.start.data();
    ep.init_stride = p.ldc;
  }
  return ep;
}

TEST(U8S8Gemm, PackQuantisesPerOutputChannel) {
  std::mt19937_64 rng(1);
  const std::size_t k = 7, n = 5, nr = 4;
  std::vector<float> w = uniform(n * k, -2.0f, 2.0f, rng);
  for (std::size_t i = 0; i < k; ++i) w[3 * k + i] = 0.0f;  // an all-zero channel
  std::vector<std::int8_t> packed(packed_gemm_size(k, n, nr, 4), 99);
  std::vector<float> scale(packed_n(n, nr), -1.0f);
  std::vector<std::int32_t> colsum(packed_n(n, nr), -1);
  pack_s8_gemm(k, n, nr, w.data(), k, packed.data(), scale.data(), colsum.data());
  ASSERT_EQ(packed.size(), 8u * 8u);  // kc 8, np 8
  for (std::size_t j = 0; j < 8; ++j) {
    float largest = 0.0f;
    for (std::size_t i = 0; j < n && i < k; ++i) largest = std::max(largest, std::abs(w[j * k + i]));
    EXPECT_FLOAT_EQ(scale[j], largest > 0 ? largest / 127.0f : 1.0f) << j;
    int sum = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      // panel j / nr, k quadruple i / 4, column j % nr, slot i % 4
      const int q = packed[(j / nr) * 8 * nr + (i / 4) * nr * 4 + (j % nr) * 4 + i % 4];
      if (j >= n || i >= k) {
        EXPECT_EQ(q, 0) << "padding at " << j << "," << i;
        continue;
      }
      EXPECT_LE(std::abs(q), 127);
      EXPECT_NEAR(q * scale[j], w[j * k + i], 0.5f * scale[j] + 1e-7f) << j << "," << i;
      sum += q;
    }
    EXPECT_EQ(colsum[j], sum) << j;
  }
  EXPECT_EQ(scale[3], 1.0f);
}

TEST(U8S8Gemm, IntegerSumsAreExact) {
  std::mt19937_64 rng(2);
  for (const Kernel& kernel : int8_kernels()) {
    for (std::size_t k : {std::size_t{3}, std::size_t{64}, std::size_t{257}}) {
      SCOPED_TRACE(::testing::Message() << kernel.name << " k " << k);
      Problem p = make_problem(kernel.mr, k, 2 * kernel.nr + 3, kernel.nr, 0, rng);
      const std::vector<float> ones(p.dequant.size(), 1.0f);
      QuantEpilogue q;
      q.dequant = ones.data();
      std::vector<float> c(p.mr * p.ldc, 0.0f);
      kernel.fn(p.mr, p.n, p.kc, p.a.data(), p.lda, p.packed.data(), c.data(), p.ldc, GemmEpilogue{}, q);
      for (std::size_t m = 0; m < p.mr; ++m) {
        for (std::size_t j = 0; j < p.n; ++j) {
          long long sum = 0;
          for (std::size_t i = 0; i < k; ++i) sum += p.a[m * p.lda + i] * quantised(p, j, i);
          ASSERT_EQ(c[m * p.ldc + j], static_cast<float>(sum)) << m << "," << j;  // |sum| < 2^24: exact
        }
      }
    }
  }
}

TEST(U8S8Gemm, MatchesTheDequantisedProduct) {
  std::mt19937_64 rng(3);
  for (const Kernel& kernel : int8_kernels()) {
    for (std::size_t mr : {std::size_t{1}, kernel.mr / 2 + 1, kernel.mr}) {
      for (std::size_t n : {std::size_t{1}, std::size_t{15}, kernel.nr, kernel.nr + 1, std::size_t{96}}) {
        for (std::size_t k : {std::size_t{5}, std::size_t{64}, std::size_t{130}}) {
          for (std::int32_t z : {0, 128}) {
            const bool init = (mr + n + k) % 2 == 0, relu = z == 0;
            SCOPED_TRACE(::testing::Message() << kernel.name << " mr " << mr << " n " << n << " k " << k << " z " << z);
            Problem p = make_problem(mr, k, n, kernel.nr, z, rng);
            QuantEpilogue q;
            q.dequant = p.dequant.data();
            q.zero_sum = p.zero_sum.data();
            q.row_scale = (mr + n) % 3 != 0 ? p.row_scale.data() : nullptr;
            const GemmEpilogue ep = epilogue(p, init, relu);
            std::vector<float> c(mr * p.ldc, 777.0f);
            kernel.fn(mr, n, p.kc, p.a.data(), p.lda, p.packed.data(), c.data(), p.ldc, ep, q);
            QuantEpilogue q8 = q;
            q8.store_u8 = true;
            q8.out_inv_scale = 40.0f;
            q8.out_zero = relu ? 0 : 128;
            std::vector<std::uint8_t> c8(mr * p.ldc, 7);
            kernel.fn(mr, n, p.kc, p.a.data(), p.lda, p.packed.data(), c8.data(), p.ldc, ep, q8);
            for (std::size_t m = 0; m < mr; ++m) {
              for (std::size_t j = 0; j < p.ldc; ++j) {
                if (j >= n) {
                  ASSERT_EQ(c[m * p.ldc + j], 777.0f) << "wrote outside the tile at " << m << "," << j;
                  ASSERT_EQ(c8[m * p.ldc + j], 7) << "wrote outside the tile at " << m << "," << j;
                  continue;
                }
                double x = init ? p.start[m * p.ldc + j] : 0.0, mag = std::abs(x);
                for (std::size_t i = 0; i < k; ++i) {
                  const double rs = q.row_scale != nullptr ? p.row_scale[m] : 1.0;
                  const double term =
                      double(p.sa) * rs * (p.a[m * p.lda + i] - z) * (double(p.wscale[j]) * quantised(p, j, i));
                  x += term;
                  mag += std::abs(term);
                }
                double y = p.scale[j] * x + p.shift[j];
                if (relu) y = std::max(y, 0.0);
                const double bound = 1e-6 * (std::abs(p.scale[j]) * mag + std::abs(p.shift[j])) + 1e-7;
                ASSERT_NEAR(c[m * p.ldc + j], y, bound) << m << "," << j;
                const double r = std::clamp(std::nearbyint(y * 40.0) + q8.out_zero, 0.0, 255.0);
                ASSERT_NEAR(c8[m * p.ldc + j], r, 1.0) << m << "," << j;  // a rounding boundary apart at most
              }
            }
          }
        }
      }
    }
  }
}

TEST(U8S8Gemm, EveryKernelGivesThePortableKernelsBits) {
  const std::vector<Kernel> kernels = int8_kernels();
  if (kernels.size() < 2) GTEST_SKIP() << "no SIMD int8 kernel on this CPU";
  std::mt19937_64 rng(4);
  for (std::size_t kk = 1; kk < kernels.size(); ++kk) {
    const Kernel& fast = kernels[kk];
    for (std::size_t mr = 1; mr <= fast.mr; ++mr) {
      for (std::size_t n : {std::size_t{3}, fast.nr - 1, 2 * fast.nr + 7}) {
        for (bool u8 : {false, true}) {
          SCOPED_TRACE(::testing::Message() << fast.name << " mr " << mr << " n " << n << " u8 " << u8);
          Problem p = make_problem(mr, 77, n, fast.nr, 128, rng);
          // The scalar kernel's tiles are narrower: its own packing of the same weights.
          Problem s = p;
          s.packed.assign(packed_gemm_size(p.k, n, 8, 4), 0);
          std::vector<float> unused_scale(packed_n(n, 8));
          std::vector<std::int32_t> unused_sum(packed_n(n, 8));
          pack_s8_gemm(p.k, n, 8, p.w.data(), p.k, s.packed.data(), unused_scale.data(), unused_sum.data());
          QuantEpilogue q;
          q.dequant = p.dequant.data();
          q.zero_sum = p.zero_sum.data();
          q.row_scale = p.row_scale.data();
          q.store_u8 = u8;
          q.out_inv_scale = 25.0f;
          q.out_zero = 128;
          const GemmEpilogue ep = epilogue(p, true, !u8);
          std::vector<float> c_fast(mr * p.ldc, 0.0f), c_ref(mr * p.ldc, 0.0f);
          fast.fn(mr, n, p.kc, p.a.data(), p.lda, p.packed.data(), c_fast.data(), p.ldc, ep, q);
          for (std::size_t m0 = 0; m0 < mr; m0 += 4) {  // the scalar kernel in tiles of 4 rows
            const std::size_t rows = std::min<std::size_t>(4, mr - m0);
            GemmEpilogue e = ep;
            e.init = p.start.data() + m0 * p.ldc;
            QuantEpilogue qs = q;
            qs.row_scale = p.row_scale.data() + m0;
            void* out = u8 ? static_cast<void*>(reinterpret_cast<std::uint8_t*>(c_ref.data()) + m0 * p.ldc)
                           : static_cast<void*>(c_ref.data() + m0 * p.ldc);
            u8s8_gemm_4x8__scalar(rows, n, p.kc, p.a.data() + m0 * p.lda, p.lda, s.packed.data(), out, p.ldc, e, qs);
          }
          ASSERT_EQ(std::memcmp(c_fast.data(), c_ref.data(), c_ref.size() * sizeof(float)), 0);
        }
      }
    }
  }
}

TEST(F32U8Quant, RowScalesZeroPointsAndTheSameBitsOnEveryIsa) {
  std::mt19937_64 rng(5);
  std::vector<F32U8QuantFn> kernels{f32_u8_quant__scalar};
#if PUSHGN_KERNELS_X86
  if (cpu_has(kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl)) kernels.push_back(f32_u8_quant__avx512bw);
#endif
  for (std::size_t cols : {std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{32}, std::size_t{64},
                           std::size_t{96}, std::size_t{97}, std::size_t{120}, std::size_t{192}, std::size_t{230}}) {
    for (bool nonnegative : {false, true}) {
      const std::size_t rows = 11, padded = packed_k(cols, 4), ld = cols + 3, lq = padded + 4;  // 11: two blocks of 8
      std::vector<float> x = uniform(rows * ld, nonnegative ? 0.0f : -3.0f, 3.0f, rng);
      for (std::size_t c = 0; c < cols; ++c) x[2 * ld + c] = 0.0f;  // a row of zeros
      // Edge rows, compared across ISAs only: denormal values (1 / scale overflows to infinity),
      // and signed zeros among small values.
      for (std::size_t c = 0; c < cols; ++c) x[4 * ld + c] = c % 3 == 0 ? 1e-44f : (c % 3 == 1 ? 0.0f : 3e-45f);
      for (std::size_t c = 0; c < cols; ++c) x[5 * ld + c] = c % 2 == 0 ? -0.0f : 1e-3f * float(c);
      // Non-finite values (a diverging model): NaN among finite values, and an infinity too.
      const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
      for (std::size_t c = 0; c < cols; ++c) x[6 * ld + c] = c % 4 == 1 ? nan : 0.5f * float(c % 7);
      for (std::size_t c = 0; c < cols; ++c)
        x[7 * ld + c] = c % 5 == 0 ? inf : (c % 5 == 2 ? -inf : (c % 5 == 3 ? nan : 1.0f));
      // Negative values where the kernel is told the input follows a ReLU (they quantise to 0),
      // among positive ones, and with -inf.
      for (std::size_t c = 0; c < cols; ++c) x[8 * ld + c] = c % 3 == 0 ? -2.5f : 0.75f * float(c % 4);
      for (std::size_t c = 0; c < cols; ++c) x[9 * ld + c] = c % 4 == 0 ? -inf : -0.5f + 0.25f * float(c % 5);
      const auto edge = [](std::size_t i) { return i >= 4 && i <= 9; };
      std::vector<std::uint8_t> ref;
      std::vector<float> ref_scale;
      for (F32U8QuantFn quant : kernels) {
        SCOPED_TRACE(::testing::Message() << "cols " << cols << " nonnegative " << nonnegative);
        std::vector<std::uint8_t> q(rows * lq, 7);
        std::vector<float> scale(rows + 1, -1.0f);  // one more: a scale written past the rows shows
        quant(rows, cols, padded, x.data(), ld, nonnegative, q.data(), lq, scale.data());
        ASSERT_EQ(scale[rows], -1.0f) << "wrote a scale past the last row";
        scale.pop_back();
        const int zero = nonnegative ? 0 : 128;
        for (std::size_t i = 0; i < rows; ++i) {
          float largest = 0.0f;
          for (std::size_t c = 0; c < cols; ++c) {
            const float v = nonnegative ? x[i * ld + c] : std::abs(x[i * ld + c]);
            largest = v > largest ? v : largest;  // NaN never the largest
          }
          if (std::isfinite(largest)) {
            EXPECT_FLOAT_EQ(scale[i], largest > 0 ? largest / (nonnegative ? 255.0f : 127.0f) : 1.0f);
          }
          for (std::size_t c = 0; c < lq; ++c) {
            const int got = q[i * lq + c];
            if (c >= padded) {
              ASSERT_EQ(got, 7) << "wrote past the padded row";
            } else if (c >= cols) {
              ASSERT_EQ(got, zero) << "padding holds the zero point";
            } else if (!edge(i)) {  // the dequantised value is within half a step of x
              ASSERT_NEAR((got - zero) * double(scale[i]), x[i * ld + c], 0.5001 * scale[i]) << i << "," << c;
            }
          }
        }
        if (ref.empty()) {
          ref = q, ref_scale = scale;
        } else {
          EXPECT_EQ(q, ref);
          EXPECT_EQ(std::memcmp(scale.data(), ref_scale.data(), scale.size() * sizeof(float)), 0);
        }
      }
    }
  }
}

// The fused residual update: y += x, and y's rows quantised as f32_u8_quant (signed) would, in
// the same bits, on every ISA; the sums land in y, and nothing past a row's padding is written.
TEST(F32VaddU8Quant, IsTheAddThenTheQuantisationOnEveryIsa) {
  std::mt19937_64 rng(6);
  std::vector<F32VaddU8QuantFn> kernels{f32_vadd_u8_quant__scalar};
#if PUSHGN_KERNELS_X86
  if (cpu_has(kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl)) kernels.push_back(f32_vadd_u8_quant__avx512bw);
#endif
  for (std::size_t cols : {std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{17}, std::size_t{32},
                           std::size_t{96}, std::size_t{120}, std::size_t{128}, std::size_t{230}}) {
    for (std::size_t rows : {std::size_t{1}, std::size_t{8}, std::size_t{19}}) {
      const std::size_t padded = packed_k(cols, 4), lx = cols + 5, ly = cols + 3, lq = padded + 4;
      const std::vector<float> x = uniform(rows * lx, -2.0f, 2.0f, rng);
      std::vector<float> y0 = uniform(rows * ly, -3.0f, 3.0f, rng);
      for (std::size_t c = 0; c < cols; ++c) y0[c] = -x[c];  // a row that sums to zeros
      if (rows > 1) {  // NaN and infinity in a sum (a diverging model), compared across ISAs
        y0[ly] = std::numeric_limits<float>::quiet_NaN();
        if (cols > 2) y0[ly + 2] = std::numeric_limits<float>::infinity();
      }
      // The reference: the two kernels the fused one replaces, one after the other.
      std::vector<float> y_ref = y0;
      f32_vadd__scalar(rows, cols, x.data(), lx, y_ref.data(), ly);
      std::vector<std::uint8_t> q_ref(rows * lq, 7);
      std::vector<float> s_ref(rows + 1, -1.0f);
      f32_u8_quant__scalar(rows, cols, padded, y_ref.data(), ly, false, q_ref.data(), lq, s_ref.data());
      for (F32VaddU8QuantFn fused : kernels) {
        SCOPED_TRACE(::testing::Message() << "cols " << cols << " rows " << rows);
        std::vector<float> y = y0;
        std::vector<std::uint8_t> q(rows * lq, 7);
        std::vector<float> scale(rows + 1, -1.0f);
        fused(rows, cols, padded, x.data(), lx, y.data(), ly, q.data(), lq, scale.data());
        EXPECT_EQ(std::memcmp(y.data(), y_ref.data(), y.size() * sizeof(float)), 0) << "the sums";
        EXPECT_EQ(q, q_ref) << "the bytes (padding, and 7 past it)";
        EXPECT_EQ(std::memcmp(scale.data(), s_ref.data(), scale.size() * sizeof(float)), 0) << "the scales";
        EXPECT_EQ(scale[0], 1.0f) << "a row of zeros";
      }
    }
  }
}

}  // namespace
}  // namespace pushgn::kernels
