// Every GEMM micro-kernel of every ISA level on this machine against a plain double loop over
// the unpacked weights, with partial tiles, strides, initial sums and each epilogue option.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "kernels/kernel_test_support.hpp"
#include "pushgn/kernels/pack.hpp"
#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

struct Case {
  std::size_t mr, nc, kc;
  bool init, alias_init, indexed, second, affine, relu;  // indexed, second: gathered start rows
};

// Start values: rows `index` (or row m) of `first`, plus those of `second` when given.
struct Start {
  std::vector<float> first, second;
  std::vector<std::int32_t> index, index2;
  std::size_t stride = 0, rows = 0;
  double at(const Case& t, std::size_t m, std::size_t n) const {
    if (!t.init) return 0.0;
    double s = first[(t.indexed ? index[m] : m) * stride + n];
    if (t.second) s += second[(t.indexed ? index2[m] : m) * stride + n];
    return s;
  }
};

// Random values exactly representable in bf16 when `bf16` (so both kernels see the same inputs).
std::vector<float> random_values(std::size_t n, std::mt19937_64& rng, bool bf16) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = bf16 ? f32_from_bf16(bf16_from_f32(u(rng))) : u(rng);
  return v;
}

std::vector<Case> cases(std::size_t mr_max, std::size_t nr) {
  std::vector<Case> out;
  for (std::size_t mr = 1; mr <= mr_max; ++mr) {  // every row count: the kernels compile a tile for each
    for (std::size_t nc :
         {std::size_t{1}, std::size_t{3}, std::size_t{15}, nr - 1, nr, nr + 1, 2 * nr + 5, std::size_t{96}}) {
      for (std::size_t kc : {std::size_t{2}, std::size_t{16}, std::size_t{64}, std::size_t{98}}) {
        const std::size_t v = out.size();
        const bool init = v % 2 == 0, alias = v % 8 == 0, indexed = !alias && v % 4 == 2, second = !alias && v % 3 == 0;
        out.push_back({mr, nc, kc, init, alias, indexed, second, v % 3 != 0, v % 5 < 3});
      }
    }
  }
  return out;
}

// c[m][n] = ep(start + sum_k a[m][k] w[n][k]) in double; also the bound on rounding error.
void expected(const Case& t, const std::vector<float>& a, std::size_t lda, const std::vector<float>& w, const Start& st,
              const std::vector<float>& scale, const std::vector<float>& shift, std::vector<double>& ref,
              std::vector<double>& bound) {
  ref.assign(t.mr * t.nc, 0.0);
  bound.assign(t.mr * t.nc, 0.0);
  for (std::size_t m = 0; m < t.mr; ++m) {
    for (std::size_t n = 0; n < t.nc; ++n) {
      double s = st.at(t, m, n), mag = std::abs(s);
      for (std::size_t k = 0; k < t.kc; ++k) {
        s += double(a[m * lda + k]) * w[n * t.kc + k];
        mag += std::abs(double(a[m * lda + k]) * w[n * t.kc + k]);
      }
      const double sc = t.affine ? scale[n] : 1.0, sh = t.affine ? shift[n] : 0.0;
      double y = sc * s + sh;
      if (t.relu) y = std::max(y, 0.0);
      ref[m * t.nc + n] = y;
      bound[m * t.nc + n] = 1e-6 * (t.kc + 2) * (std::abs(sc) * mag + std::abs(sh)) + 1e-7;
    }
  }
}

// Random start rows for `t` (5 source rows gathered by random indices when indexed).
Start random_start(const Case& t, std::size_t stride, std::mt19937_64& rng) {
  Start st;
  st.stride = stride;
  st.rows = t.indexed ? 5 : t.mr;
  st.first = random_values(st.rows * stride, rng, false);
  st.second = random_values(st.rows * stride, rng, false);
  for (std::size_t m = 0; m < t.mr; ++m) {
    st.index.push_back(static_cast<std::int32_t>(rng() % st.rows));
    st.index2.push_back(static_cast<std::int32_t>(rng() % st.rows));
  }
  return st;
}

// Points `ep` at the start values of `st` (init aliasing c when t.alias_init).
void set_start(const Case& t, const Start& st, float* c, GemmEpilogue& ep) {
  if (!t.init) return;
  ep.init = t.alias_init ? c : st.first.data();
  ep.init_stride = st.stride;
  ep.init_index = t.indexed ? st.index.data() : nullptr;
  if (t.second) {
    ep.init2 = st.second.data();
    ep.init2_stride = st.stride;
    ep.init2_index = t.indexed ? st.index2.data() : nullptr;
  }
}

class GemmKernels : public ::testing::TestWithParam<Isa> {};

TEST_P(GemmKernels, F32MatchesPlainLoop) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(1);
  const std::size_t nr = kt.f32_gemm_nr;
  for (const Case& t : cases(kt.f32_gemm_mr, nr)) {
    for (const F32GemmFn kernel : {kt.f32_gemm, kt.f32_gemm_one_row}) {
      if (kernel == kt.f32_gemm_one_row && t.mr != 1) continue;
      SCOPED_TRACE(::testing::Message() << "mr " << t.mr << " nc " << t.nc << " kc " << t.kc
                                        << (kernel == kt.f32_gemm ? "" : " one-row kernel"));
      const std::size_t lda = t.kc + 3, ldc = t.nc + 5, np = packed_n(t.nc, nr);
      const std::vector<float> a = random_values(t.mr * lda, rng, false), w = random_values(t.nc * t.kc, rng, false);
      const std::vector<float> scale = random_values(np, rng, false), shift = random_values(np, rng, false);
      const Start st = random_start(t, ldc, rng);
      std::vector<float> c(t.mr * ldc + 7, 12345.0f);
      if (t.alias_init) std::copy(st.first.begin(), st.first.end(), c.begin());
      const std::vector<float> before = c;
      std::vector<float> packed(packed_gemm_size(t.kc, t.nc, nr, 1));
      pack_f32_gemm(t.kc, t.nc, nr, w.data(), t.kc, packed.data());
      GemmEpilogue ep;
      ep.scale = t.affine ? scale.data() : nullptr;
      ep.shift = t.affine ? shift.data() : nullptr;
      ep.relu = t.relu;
      set_start(t, st, c.data(), ep);
      std::vector<double> ref, bound;
      expected(t, a, lda, w, st, scale, shift, ref, bound);
      kernel(t.mr, t.nc, t.kc, a.data(), lda, packed.data(), c.data(), ldc, ep);
      for (std::size_t m = 0; m < t.mr; ++m) {
        for (std::size_t n = 0; n < ldc; ++n) {
          const float got = c[m * ldc + n];
          if (n < t.nc) {
            ASSERT_NEAR(got, ref[m * t.nc + n], bound[m * t.nc + n]) << "row " << m << " col " << n;
          } else {
            ASSERT_EQ(got, before[m * ldc + n]) << "wrote outside the tile at row " << m << " col " << n;
          }
        }
      }
      for (std::size_t i = t.mr * ldc; i < c.size(); ++i) ASSERT_EQ(c[i], before[i]) << "wrote past the last row";
    }
  }
}

// A row's result must not depend on how many rows share the call (thread-count determinism).
TEST_P(GemmKernels, F32RowsIndependentOfTileRows) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(2);
  const std::size_t mr = kt.f32_gemm_mr, nc = 70, kc = 53, nr = kt.f32_gemm_nr;
  const std::vector<float> a = random_values(mr * kc, rng, false), w = random_values(nc * kc, rng, false);
  std::vector<float> packed(packed_gemm_size(kc, nc, nr, 1));
  pack_f32_gemm(kc, nc, nr, w.data(), kc, packed.data());
  const std::vector<float> scale = random_values(packed_n(nc, nr), rng, false),
                           shift = random_values(packed_n(nc, nr), rng, false);
  const std::vector<float> start = random_values(mr * nc, rng, false);
  std::vector<float> all(mr * nc), one(nc);
  GemmEpilogue ep;
  ep.scale = scale.data();
  ep.shift = shift.data();
  ep.init = start.data();
  ep.init_stride = nc;
  ep.relu = true;
  kt.f32_gemm(mr, nc, kc, a.data(), kc, packed.data(), all.data(), nc, ep);
  for (std::size_t m = 0; m < mr; ++m) {
    ep.init = start.data() + m * nc;
    for (const F32GemmFn kernel : {kt.f32_gemm, kt.f32_gemm_one_row}) {
      std::fill(one.begin(), one.end(), 0.0f);
      kernel(1, nc, kc, a.data() + m * kc, kc, packed.data(), one.data(), nc, ep);
      ASSERT_EQ(std::memcmp(one.data(), all.data() + m * nc, nc * sizeof(float)), 0) << "row " << m;
    }
  }
}

TEST_P(GemmKernels, Bf16RowsIndependentOfTileRows) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(9);
  const std::size_t mr = kt.bf16_gemm_mr, nc = 150, kc = 54, nr = kt.bf16_gemm_nr;
  const std::vector<float> a = random_values(mr * kc, rng, true), w = random_values(nc * kc, rng, true);
  std::vector<bf16> a16(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) a16[i] = bf16_from_f32(a[i]);
  std::vector<bf16> packed(packed_gemm_size(kc, nc, nr, 2));
  pack_bf16_gemm(kc, nc, nr, w.data(), kc, packed.data());
  const std::vector<float> shift = random_values(packed_n(nc, nr), rng, false);
  for (bool store_bf16 : {false, true}) {
    GemmEpilogue ep;
    ep.shift = shift.data();
    ep.store_bf16 = store_bf16;
    const std::size_t bytes = store_bf16 ? sizeof(bf16) : sizeof(float);
    std::vector<char> all(mr * nc * bytes), one(nc * bytes), some(mr * nc * bytes);
    kt.bf16_gemm(mr, nc, kc, a16.data(), kc, packed.data(), all.data(), nc, ep);
    for (std::size_t m = 0; m < mr; ++m) {
      for (const Bf16GemmFn kernel : {kt.bf16_gemm, kt.bf16_gemm_one_row}) {
        std::fill(one.begin(), one.end(), 0);
        kernel(1, nc, kc, a16.data() + m * kc, kc, packed.data(), one.data(), nc, ep);
        ASSERT_EQ(std::memcmp(one.data(), all.data() + m * nc * bytes, nc * bytes), 0) << "row " << m;
      }
    }
    // Every tile height (tiles of up to 6 rows take two panels at a time): the same bits per row.
    for (std::size_t rows = 2; rows < mr; ++rows) {
      for (std::size_t first = 0; first + rows <= mr; first += rows) {
        std::fill(some.begin(), some.end(), 0);
        kt.bf16_gemm(rows, nc, kc, a16.data() + first * kc, kc, packed.data(), some.data(), nc, ep);
        ASSERT_EQ(std::memcmp(some.data(), all.data() + first * nc * bytes, rows * nc * bytes), 0)
            << rows << " rows from row " << first;
      }
    }
  }
}

TEST_P(GemmKernels, Bf16MatchesPlainLoop) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(3);
  const std::size_t nr = kt.bf16_gemm_nr;
  for (const Case& t : cases(kt.bf16_gemm_mr, nr)) {
    for (const Bf16GemmFn kernel : {kt.bf16_gemm, kt.bf16_gemm_one_row}) {
      if (kernel == kt.bf16_gemm_one_row && t.mr != 1) continue;
      for (bool store_bf16 : {false, true}) {
        SCOPED_TRACE(::testing::Message()
                     << "mr " << t.mr << " nc " << t.nc << " kc " << t.kc << " bf16 out " << store_bf16);
        const std::size_t lda = t.kc + 4, ldc = t.nc + 5, np = packed_n(t.nc, nr);
        const std::vector<float> a = random_values(t.mr * lda, rng, true), w = random_values(t.nc * t.kc, rng, true);
        const std::vector<float> scale = random_values(np, rng, false), shift = random_values(np, rng, false);
        Case u = t;
        u.alias_init = false;  // c may be bf16: start values come from their own rows
        const Start st = random_start(u, ldc, rng);
        std::vector<bf16> a16(a.size());
        for (std::size_t i = 0; i < a.size(); ++i) a16[i] = bf16_from_f32(a[i]);
        std::vector<bf16> packed(packed_gemm_size(t.kc, t.nc, nr, 2));
        pack_bf16_gemm(t.kc, t.nc, nr, w.data(), t.kc, packed.data());
        GemmEpilogue ep;
        ep.scale = t.affine ? scale.data() : nullptr;
        ep.shift = t.affine ? shift.data() : nullptr;
        ep.relu = t.relu;
        ep.store_bf16 = store_bf16;
        set_start(u, st, nullptr, ep);
        std::vector<double> ref, bound;
        expected(u, a, lda, w, st, scale, shift, ref, bound);
        std::vector<float> c32(t.mr * ldc, 777.0f);
        std::vector<bf16> c16(t.mr * ldc, 0x7F7F);
        kernel(t.mr, t.nc, t.kc, a16.data(), lda, packed.data(),
               store_bf16 ? static_cast<void*>(c16.data()) : static_cast<void*>(c32.data()), ldc, ep);
        for (std::size_t m = 0; m < t.mr; ++m) {
          for (std::size_t n = 0; n < ldc; ++n) {
            const std::size_t i = m * ldc + n;
            if (n >= t.nc) {
              ASSERT_TRUE(store_bf16 ? c16[i] == 0x7F7F : c32[i] == 777.0f)
                  << "wrote outside the tile at " << m << "," << n;
              continue;
            }
            const double r = ref[m * t.nc + n];
            if (store_bf16) {  // rounded once more: half a bf16 ulp
              ASSERT_NEAR(f32_from_bf16(c16[i]), r, bound[m * t.nc + n] + std::abs(r) * 0x1p-8) << m << "," << n;
            } else {
              ASSERT_NEAR(c32[i], r, bound[m * t.nc + n]) << m << "," << n;
            }
          }
        }
      }
    }
  }
}

TEST(Pack, LayoutAndPadding) {
  // 5 x 3 weights ([n x k]) into panels of 4 columns, k pairs for bf16.
  std::vector<float> w(5 * 3);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = static_cast<float>(i + 1);
  std::vector<float> p(packed_gemm_size(3, 5, 4, 1));
  ASSERT_EQ(p.size(), 3u * 8u);
  pack_f32_gemm(3, 5, 4, w.data(), 3, p.data());
  for (std::size_t n = 0; n < 8; ++n) {
    for (std::size_t k = 0; k < 3; ++k) {
      const float want = n < 5 ? w[n * 3 + k] : 0.0f;
      EXPECT_EQ(p[(n / 4) * 3 * 4 + k * 4 + n % 4], want) << n << "," << k;
    }
  }
  std::vector<bf16> q(packed_gemm_size(3, 5, 4, 2));
  ASSERT_EQ(q.size(), 4u * 8u);
  pack_bf16_gemm(3, 5, 4, w.data(), 3, q.data());
  for (std::size_t n = 0; n < 8; ++n) {
    for (std::size_t k = 0; k < 4; ++k) {
      const float want = n < 5 && k < 3 ? w[n * 3 + k] : 0.0f;
      EXPECT_EQ(f32_from_bf16(q[(n / 4) * 4 * 4 + (k / 2) * 8 + (n % 4) * 2 + k % 2]), want) << n << "," << k;
    }
  }
}

TEST(Pack, RowsLayoutEqualsPackOfTranspose) {
  // A [k x n] = 7 x 5 matrix with a row stride of 6, packed directly and through its transpose.
  const std::size_t k = 7, n = 5, nr = 4, stride = 6;
  std::vector<float> b(k * stride, -1.0f), t(n * k);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      b[i * stride + j] = static_cast<float>(10 * i + j);
      t[j * k + i] = b[i * stride + j];
    }
  }
  std::vector<float> direct(packed_gemm_size(k, n, nr, 1), 99.0f), via(direct.size(), 77.0f);
  pack_f32_gemm_rows(k, n, nr, b.data(), stride, direct.data());
  pack_f32_gemm(k, n, nr, t.data(), k, via.data());
  EXPECT_EQ(direct, via);
}

// C (+)= A^T B on k-major operands against a double loop: every tile shape up to the kernel's
// MR x NR, strides wider than the tile, long k, and nothing written outside the tile.
TEST_P(GemmKernels, F32TransposedMatchesPlainLoop) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(5);
  const std::size_t mr_max = kt.f32_gemm_tn_mr, nr = kt.f32_gemm_tn_nr;
  for (std::size_t mr = 1; mr <= mr_max; ++mr) {
    for (std::size_t nc : {std::size_t{1}, std::size_t{3}, nr / 2 + 1, nr - 1, nr}) {
      for (std::size_t kc : {std::size_t{1}, std::size_t{7}, std::size_t{300}}) {
        for (bool accumulate : {false, true}) {
          SCOPED_TRACE(::testing::Message()
                       << "mr " << mr << " nc " << nc << " kc " << kc << " accumulate " << accumulate);
          const std::size_t lda = mr + 5, ldb = nc + 3, ldc = nc + 4;
          const std::vector<float> a = random_values(kc * lda, rng, false), b = random_values(kc * ldb, rng, false);
          std::vector<float> c = random_values(mr * ldc + 9, rng, false);
          const std::vector<float> before = c;
          kt.f32_gemm_tn(mr, nc, kc, a.data(), lda, b.data(), ldb, c.data(), ldc, accumulate);
          for (std::size_t m = 0; m < mr; ++m) {
            for (std::size_t n = 0; n < ldc; ++n) {
              if (n >= nc) {
                ASSERT_EQ(c[m * ldc + n], before[m * ldc + n]) << "wrote outside the tile at " << m << "," << n;
                continue;
              }
              double s = accumulate ? before[m * ldc + n] : 0.0, mag = std::abs(s);
              for (std::size_t k = 0; k < kc; ++k) {
                s += double(a[k * lda + m]) * b[k * ldb + n];
                mag += std::abs(double(a[k * lda + m]) * b[k * ldb + n]);
              }
              ASSERT_NEAR(c[m * ldc + n], s, 1e-6 * (kc + 2) * mag + 1e-7) << "row " << m << " col " << n;
            }
          }
          for (std::size_t i = mr * ldc; i < c.size(); ++i) ASSERT_EQ(c[i], before[i]) << "wrote past the last row";
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Isa, GemmKernels, ::testing::ValuesIn(test::supported_kernel_isas()),
                         [](const ::testing::TestParamInfo<Isa>& i) { return std::string(isa_name(i.param)); });

}  // namespace
}  // namespace pushgn::kernels
