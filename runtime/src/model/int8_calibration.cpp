// int8 calibration: the clips of docs/weight-format.md (version 4) from the plain fp32 forward
// pass over sample graphs: each hidden layer's ReLU output per set (out_clip), and |x| of each
// latent block of the core and decoder MLPs' inputs per set (in_clip).
//
// Two passes over the sample: the largest value of each clip's population first, then a
// histogram of kBins equal bins over [0, largest], from which the percentile is read; exact at
// 100 (the largest value), otherwise the upper edge of the bin where the cumulative count
// reaches it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/reference_forward.hpp"

namespace pushgn {
namespace {

constexpr std::size_t kBins = 1 << 14;

// One population of values (>= 0) and its histogram.
struct Population {
  float largest = 0.0f;
  std::vector<long long> bins;
};

// The populations of every clip a calibrated model holds, addressed by layer and set.
class ClipTable {
 public:
  explicit ClipTable(const ModelParams& p) : params_(p) {
    for (int m = 0; m < kMlpCount; ++m) {
      const auto id = static_cast<MlpId>(m);
      sets_[m] = p.arch.norm_sets(id);
      blocks_[m] = p.arch.input_blocks(id);
      out_first_[m] = populations_.size();
      populations_.resize(populations_.size() + (p.mlps[m].size() - 1) * static_cast<std::size_t>(sets_[m]));
      in_first_[m] = populations_.size();
      populations_.resize(populations_.size() + blocks_[m].size() * static_cast<std::size_t>(sets_[m]));
    }
  }

  void start_histograms() {
    histogram_ = true;
    for (Population& q : populations_) q.bins.assign(kBins, 0);
  }

  // A layer's output (input = false) or an MLP's input as the reference pass shows it.
  void see(MlpId m, std::size_t layer, int set, bool input, const float* x, std::size_t rows, std::size_t width) {
    const auto s = static_cast<std::size_t>(set);
    if (!input) {
      if (layer + 1 >= params_.mlps[m].size()) return;  // an MLP's output: no clip
      add(populations_[out_first_[m] + layer * static_cast<std::size_t>(sets_[m]) + s], x, rows, width, 0, width,
          false);
      return;
    }
    std::size_t column = 0;
    for (std::size_t b = 0; b < blocks_[m].size(); ++b) {
      const auto w = static_cast<std::size_t>(blocks_[m][b]);
      add(populations_[in_first_[m] + s * blocks_[m].size() + b], x, rows, width, column, w, true);
      column += w;
    }
  }

  // The clips into `out` (sized as the table's model).
  void write(ModelParams& out, double percentile) const {
    for (int m = 0; m < kMlpCount; ++m) {
      auto& layers = out.mlps[m];
      const auto sets = static_cast<std::size_t>(sets_[m]);
      for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
        layers[l].out_clip.resize(sets);
        for (std::size_t s = 0; s < sets; ++s)
          layers[l].out_clip[s] = clip(populations_[out_first_[m] + l * sets + s], percentile);
      }
      const std::size_t blocks = blocks_[m].size();
      layers[0].in_clip.resize(sets * blocks);
      for (std::size_t k = 0; k < sets * blocks; ++k)
        layers[0].in_clip[k] = clip(populations_[in_first_[m] + k], percentile);
    }
  }

 private:
  // Columns [first, first + count) of rows x width values (their magnitudes when `magnitude`).
  void add(Population& q, const float* x, std::size_t rows, std::size_t width, std::size_t first, std::size_t count,
           bool magnitude) const {
    if (!histogram_) {
      for (std::size_t i = 0; i < rows; ++i) {
        for (std::size_t c = first; c < first + count; ++c) {
          const float v = magnitude ? std::abs(x[i * width + c]) : x[i * width + c];
          q.largest = v > q.largest ? v : q.largest;  // NaN never enters
        }
      }
      return;
    }
    const float per = q.largest > 0.0f ? static_cast<float>(kBins) / q.largest : 0.0f;
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t c = first; c < first + count; ++c) {
        const float v = (magnitude ? std::abs(x[i * width + c]) : x[i * width + c]) * per;  // in [0, kBins]
        ++q.bins[v > 0.0f ? std::min(static_cast<std::size_t>(v), kBins - 1) : 0];
      }
    }
  }

  // The clip of a population at `percentile`; one that is all zeros gets 1 (any positive clip
  // quantises zeros exactly).
  static float clip(const Population& q, double percentile) {
    if (!(q.largest >= std::numeric_limits<float>::min())) return 1.0f;
    if (percentile >= 100.0) return q.largest;
    long long total = 0;
    for (long long n : q.bins) total += n;
    const double want = percentile / 100.0 * static_cast<double>(total);
    long long seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += q.bins[b];
      if (static_cast<double>(seen) >= want) {
        const float edge = q.largest * static_cast<float>(b + 1) / static_cast<float>(kBins);
        return std::max(edge, std::numeric_limits<float>::min());
      }
    }
    return q.largest;
  }

  const ModelParams& params_;
  int sets_[kMlpCount] = {};
  std::vector<int> blocks_[kMlpCount];
  std::size_t out_first_[kMlpCount] = {}, in_first_[kMlpCount] = {};
  std::vector<Population> populations_;
  bool histogram_ = false;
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

  ModelParams out = params;
  out.clear_int8_calibration();
  ClipTable table(out);
  GraphPrediction scratch;
  const detail::LayerObserver observe = [&](MlpId m, std::size_t layer, int set, bool input, const float* values,
                                            std::size_t rows, std::size_t width) {
    table.see(m, layer, set, input, values, rows, width);
  };
  const auto pass = [&] {
    for (const GraphBatch& b : batches) detail::reference_forward(out, b, scratch, observe);
  };
  pass();
  if (percentile < 100.0) {
    table.start_histograms();
    pass();
  }
  table.write(out, percentile);
  out.validate();
  return out;
}

}  // namespace pushgn
