// fp32 GEMM for a single row, up to 128 columns (4 panels of the 8x32 kernel's packing, 8 zmm
// accumulators) per pass, AVX-512F. With one row the 8x32 kernel would compute 8 copies of it;
// this kernel does the same per-column arithmetic in the same order once, so its results equal
// the 8x32 kernel's bit for bit.
#include <immintrin.h>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kNr = 32;  // packing panel (the 8x32 kernel's)

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

// Columns [n0, n0 + 32 * P) (P panels; lanes past nc masked off).
template <std::size_t P>
void pass(std::size_t n0, std::size_t nc, std::size_t kc, const float* a, const float* w, float* c, const float* init,
          const float* init2, const GemmEpilogue& ep) {
  constexpr std::size_t kV = 2 * P;
  __mmask16 mask[kV];
  for (std::size_t v = 0; v < kV; ++v) {
    const std::size_t first = n0 + 16 * v;
    mask[v] = lanes(first < nc ? nc - first : 0);
  }
  __m512 acc[kV];
  for (std::size_t v = 0; v < kV; ++v) {
    acc[v] = init != nullptr ? _mm512_maskz_loadu_ps(mask[v], init + n0 + 16 * v) : _mm512_setzero_ps();
    if (init2 != nullptr) acc[v] = _mm512_add_ps(acc[v], _mm512_maskz_loadu_ps(mask[v], init2 + n0 + 16 * v));
  }
  const float* wp = w + (n0 / kNr) * kc * kNr;
  for (std::size_t k = 0; k < kc; ++k) {
    const __m512 x = _mm512_set1_ps(a[k]);
    for (std::size_t v = 0; v < kV; ++v) {
      acc[v] = _mm512_fmadd_ps(x, _mm512_loadu_ps(wp + (v / 2) * kc * kNr + k * kNr + (v % 2) * 16), acc[v]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t v = 0; v < kV; ++v) {
    const std::size_t n = n0 + 16 * v;
    const __m512 s = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n) : _mm512_set1_ps(1.0f);
    const __m512 t = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n) : zero;
    __m512 y = _mm512_fmadd_ps(acc[v], s, t);
    if (ep.relu) y = _mm512_max_ps(y, zero);
    _mm512_mask_storeu_ps(c + n, mask[v], y);
  }
}

}  // namespace

void f32_gemm_1x128__avx512f(std::size_t /*mr = 1*/, std::size_t nc, std::size_t kc, const float* a,
                             std::size_t /*a_stride*/, const float* w, float* c, std::size_t /*c_stride*/,
                             const GemmEpilogue& ep) {
  const float* init =
      ep.init != nullptr ? ep.init + (ep.init_index != nullptr ? ep.init_index[0] : 0) * ep.init_stride : nullptr;
  const float* init2 = init != nullptr && ep.init2 != nullptr
                           ? ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[0] : 0) * ep.init2_stride
                           : nullptr;
  for (std::size_t n0 = 0; n0 < nc; n0 += 4 * kNr) {
    switch ((nc - n0 + kNr - 1) / kNr) {
      case 1:
        pass<1>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      case 2:
        pass<2>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      case 3:
        pass<3>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      default:
        pass<4>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
    }
  }
}

}  // namespace pushgn::kernels
