// int8 calibration: the clip of every hidden layer's output per set, from the plain fp32 forward
// pass over sample graphs (docs/weight-format.md, version 4; docs/performance.md, "Calibrated int8").
//
// Two passes over the sample: the largest output of each (layer, set) first, then a histogram of
// kBins equal bins over [0, largest], from which the percentile is read; exact at 100 (the
// largest output), otherwise the upper edge of the bin where the cumulative count reaches it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/reference_forward.hpp"

namespace pushgn {
namespace {

constexpr std::size_t kBins = 1 << 14;

// One histogram per hidden layer and set: slot index (mlp, layer, set) -> dense index.
class ClipTable {
 public:
  explicit ClipTable(const ModelParams& p) {
    for (int m = 0; m < kMlpCount; ++m) {
      first_[m] = slots_;
      sets_[m] = p.arch.norm_sets(static_cast<MlpId>(m));
      slots_ += (p.mlps[m].size() - 1) * static_cast<std::size_t>(sets_[m]);
    }
    largest_.assign(slots_, 0.0f);
  }

  // The slot of a hidden layer's set, or -1 for an MLP's last layer.
  long slot(const ModelParams& p, MlpId m, std::size_t layer, int set) const {
    if (layer + 1 >= p.mlps[m].size()) return -1;
    return static_cast<long>(first_[m] + layer * static_cast<std::size_t>(sets_[m]) + static_cast<std::size_t>(set));
  }

  void see_largest(long s, const float* x, std::size_t n) {
    float& m = largest_[static_cast<std::size_t>(s)];
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, x[i]);  // ReLU outputs: >= 0, never NaN
  }

  void start_histograms() { counts_.assign(slots_ * kBins, 0); }

  void count(long s, const float* x, std::size_t n) {
    const auto k = static_cast<std::size_t>(s);
    const float top = largest_[k];
    long long* bins = counts_.data() + k * kBins;
    const float per = top > 0.0f ? static_cast<float>(kBins) / top : 0.0f;
    for (std::size_t i = 0; i < n; ++i) {
      const float v = x[i] * per;  // in [0, kBins] for outputs in [0, top]
      ++bins[v > 0.0f ? std::min(static_cast<std::size_t>(v), kBins - 1) : 0];
    }
  }

  // The clip of slot s at `percentile`; a layer that never fired gets 1 (any positive clip
  // quantises its zeros exactly).
  float clip(long s, double percentile) const {
    const auto k = static_cast<std::size_t>(s);
    const float top = largest_[k];
    if (!(top >= std::numeric_limits<float>::min())) return 1.0f;
    if (percentile >= 100.0) return top;
    const long long* bins = counts_.data() + k * kBins;
    long long total = 0;
    for (std::size_t b = 0; b < kBins; ++b) total += bins[b];
    const double want = percentile / 100.0 * static_cast<double>(total);
    long long seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins[b];
      if (static_cast<double>(seen) >= want) {
        const float edge = top * static_cast<float>(b + 1) / static_cast<float>(kBins);
        return std::max(edge, std::numeric_limits<float>::min());
      }
    }
    return top;
  }

 private:
  std::size_t first_[kMlpCount] = {};
  int sets_[kMlpCount] = {};
  std::size_t slots_ = 0;
  std::vector<float> largest_;
  std::vector<long long> counts_;
};

}  // namespace

ModelParams calibrate_int8(const ModelParams& params, std::span<const GraphBatch> batches, double percentile) {
  params.validate();
  if (!(percentile > 0.0 && percentile <= 100.0)) {
    throw Error("int8 calibration: percentile " + std::to_string(percentile) + " is outside (0, 100]");
  }
  long long graphs = 0;
  for (const GraphBatch& b : batches) graphs += b.graphs();
  if (graphs == 0) throw Error("int8 calibration: no sample graphs");

  ClipTable table(params);
  GraphPrediction scratch;
  const auto pass = [&](bool histogram) {
    const detail::LayerObserver observe = [&](MlpId m, std::size_t layer, int set, const float* values,
                                              std::size_t rows, std::size_t width) {
      const long s = table.slot(params, m, layer, set);
      if (s < 0) return;
      if (histogram) {
        table.count(s, values, rows * width);
      } else {
        table.see_largest(s, values, rows * width);
      }
    };
    for (const GraphBatch& b : batches) detail::reference_forward(params, b, scratch, observe);
  };
  pass(false);
  if (percentile < 100.0) {
    table.start_histograms();
    pass(true);
  }

  ModelParams out = params;
  for (int m = 0; m < kMlpCount; ++m) {
    auto& layers = out.mlps[m];
    for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
      layers[l].out_clip.resize(static_cast<std::size_t>(layers[l].sets));
      for (int s = 0; s < layers[l].sets; ++s)
        layers[l].out_clip[static_cast<std::size_t>(s)] =
            table.clip(table.slot(out, static_cast<MlpId>(m), l, s), percentile);
    }
  }
  out.validate();
  return out;
}

}  // namespace pushgn
