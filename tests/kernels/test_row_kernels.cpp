// The row kernels of every ISA level against plain loops. Sums run in the same order as the
// loops, so results must match bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "kernels/kernel_test_support.hpp"
#include "pushgn/kernels/pack.hpp"
#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

std::vector<float> random_values(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

const std::size_t kWidths[] = {1, 3, 15, 16, 17, 63, 64, 65, 96, 130};

class RowKernels : public ::testing::TestWithParam<Isa> {};

TEST_P(RowKernels, SegmentedAndGatheredSums) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(4);
  for (std::size_t cols : kWidths) {
    for (bool gathered : {false, true}) {
      const std::size_t rows = 57, stride = cols + 3, segments = 13, out_stride = cols + 2;
      const std::vector<float> src = random_values(rows * stride, rng);
      // Random segment lengths (some empty) covering all rows; an index permutation when gathered.
      std::vector<std::int32_t> offsets{0};
      std::uniform_int_distribution<int> len(0, 9);
      for (std::size_t s = 0; s + 1 < segments; ++s)
        offsets.push_back(std::min<std::int32_t>(offsets.back() + len(rng), rows));
      offsets.push_back(rows);
      std::vector<std::int32_t> index(rows);
      for (std::size_t i = 0; i < rows; ++i) index[i] = static_cast<std::int32_t>(i);
      std::shuffle(index.begin(), index.end(), rng);
      std::vector<float> out(segments * out_stride, -5.0f);
      kt.f32_segsum(segments, cols, src.data(), stride, offsets.data(), gathered ? index.data() : nullptr, out.data(),
                    out_stride);
      for (std::size_t s = 0; s < segments; ++s) {
        for (std::size_t c = 0; c < out_stride; ++c) {
          float want = 0.0f;
          for (std::int32_t j = offsets[s]; j < offsets[s + 1]; ++j)
            want += src[(gathered ? index[j] : j) * stride + c];
          if (c >= cols) want = -5.0f;
          ASSERT_EQ(out[s * out_stride + c], want) << "cols " << cols << " segment " << s << " col " << c;
        }
      }
    }
  }
}

TEST_P(RowKernels, GatherAdd) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(5);
  for (std::size_t cols : kWidths) {
    const std::size_t rows = 23, na = 7, nb = 5, sa = cols + 1, sb = cols + 4, so = cols + 2;
    const std::vector<float> a = random_values(na * sa, rng), b = random_values(nb * sb, rng);
    std::vector<std::int32_t> ia(rows), ib(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      ia[i] = static_cast<std::int32_t>(rng() % na);
      ib[i] = static_cast<std::int32_t>(rng() % nb);
    }
    for (int mode = 0; mode < 3; ++mode) {  // a[ia] + b[ib], a[ia] alone, in place a[i] + b[ib]
      std::vector<float> base = random_values(rows * so, rng), out = base;
      if (mode == 2) {
        kt.f32_gather_add(rows, cols, out.data(), so, nullptr, b.data(), sb, ib.data(), out.data(), so);
      } else {
        kt.f32_gather_add(rows, cols, a.data(), sa, ia.data(), mode == 0 ? b.data() : nullptr, sb, ib.data(),
                          out.data(), so);
      }
      for (std::size_t i = 0; i < rows; ++i) {
        for (std::size_t c = 0; c < so; ++c) {
          float want = base[i * so + c];
          if (c < cols) {
            if (mode == 0) want = a[ia[i] * sa + c] + b[ib[i] * sb + c];
            if (mode == 1) want = a[ia[i] * sa + c];
            if (mode == 2) want = base[i * so + c] + b[ib[i] * sb + c];
          }
          ASSERT_EQ(out[i * so + c], want) << "mode " << mode << " cols " << cols << " row " << i << " col " << c;
        }
      }
    }
  }
}

TEST_P(RowKernels, AddInPlace) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(6);
  for (std::size_t cols : kWidths) {
    const std::size_t rows = 9, sx = cols + 3, sy = cols + 1;
    const std::vector<float> x = random_values(rows * sx, rng), y0 = random_values(rows * sy, rng);
    std::vector<float> y = y0;
    kt.f32_vadd(rows, cols, x.data(), sx, y.data(), sy);
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t c = 0; c < sy; ++c) {
        ASSERT_EQ(y[i * sy + c], c < cols ? y0[i * sy + c] + x[i * sx + c] : y0[i * sy + c]);
      }
    }
  }
}

TEST_P(RowKernels, Bf16ConversionRoundsToNearestEven) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(7);
  std::vector<float> x = random_values(200, rng);
  // Ties (exactly half an ulp) both ways, infinities, NaN, large and small normal numbers.
  const float specials[] = {1.00390625f,
                            1.01171875f,
                            -1.00390625f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            3.0e38f,
                            -1.5e-38f,
                            0.0f,
                            -0.0f};
  for (std::size_t i = 0; i < std::size(specials); ++i) x[i] = specials[i];
  std::vector<bf16> out(x.size(), 0xABCD);
  kt.f32_bf16_cvt(10, 20, x.data(), 20, out.data(), 20);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i])) {
      EXPECT_TRUE(std::isnan(f32_from_bf16(out[i])));
      continue;
    }
    std::uint32_t bits;
    std::memcpy(&bits, &x[i], 4);
    const std::uint32_t lower = bits & 0xFFFF0000u, upper = lower + 0x10000u, rest = bits & 0xFFFFu;
    const std::uint32_t want = rest > 0x8000u || (rest == 0x8000u && (lower & 0x10000u)) ? upper : lower;
    EXPECT_EQ(out[i], static_cast<bf16>(want >> 16)) << x[i];
  }
  EXPECT_EQ(out[0], 0x3F80);  // 1 + 2^-8: tie, rounds to even (1.0)
  EXPECT_EQ(out[1], 0x3F82);  // 1 + 3 * 2^-8: tie, rounds up to even
}

INSTANTIATE_TEST_SUITE_P(Isa, RowKernels, ::testing::ValuesIn(test::supported_kernel_isas()),
                         [](const ::testing::TestParamInfo<Isa>& i) { return std::string(isa_name(i.param)); });

TEST(KernelIsa, NamesRoundTripAndDetectionIsConsistent) {
  for (Isa isa : test::supported_kernel_isas()) {
    Isa back;
    ASSERT_TRUE(parse_isa(isa_name(isa), back));
    EXPECT_EQ(back, isa);
    EXPECT_TRUE(isa_supported(isa));
    EXPECT_EQ(kernel_table(isa).isa, isa);
  }
  Isa dummy;
  EXPECT_FALSE(parse_isa("avx9000", dummy));
  EXPECT_FALSE(parse_isa(nullptr, dummy));
  EXPECT_EQ(best_kernel_table().isa, best_isa());
}

}  // namespace
}  // namespace pushgn::kernels
