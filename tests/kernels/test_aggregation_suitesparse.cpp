// The aggregation kernel (segmented and index-gathered receiver sums) of every ISA level against
// SuiteSparse (CHOLMOD and CXSparse: incidence matrix times edge features) on random sparse graphs.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "kernel_suitesparse.hpp"
#include "kernels/kernel_test_support.hpp"
#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

struct SparseGraph {
  int nodes = 0;
  std::vector<std::int32_t> receivers;  // one per edge, any order
  std::vector<std::int32_t> offsets;    // CSR over receivers: [nodes + 1]
  std::vector<std::int32_t> order;      // edges sorted by receiver (stable)
};

SparseGraph random_graph(int nodes, double density, std::mt19937_64& rng) {
  SparseGraph g;
  g.nodes = nodes;
  std::uniform_real_distribution<double> u(0, 1);
  for (int r = 0; r < nodes; ++r) {
    for (int s = 0; s < nodes; ++s) {
      if (s != r && u(rng) < density) g.receivers.push_back(r);
    }
  }
  std::shuffle(g.receivers.begin(), g.receivers.end(), rng);
  g.offsets.assign(nodes + 1, 0);
  for (std::int32_t r : g.receivers) ++g.offsets[r + 1];
  for (int r = 0; r < nodes; ++r) g.offsets[r + 1] += g.offsets[r];
  std::vector<std::int32_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  g.order.resize(g.receivers.size());
  for (std::size_t k = 0; k < g.receivers.size(); ++k) g.order[fill[g.receivers[k]]++] = static_cast<std::int32_t>(k);
  return g;
}

class AggregationVsSuiteSparse : public ::testing::TestWithParam<Isa> {};

TEST_P(AggregationVsSuiteSparse, RandomSparseGraphs) {
  const KernelTable& kt = kernel_table(GetParam());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<float> value(-1, 1);
  for (int nodes : {1, 2, 7, 40, 150}) {
    for (double density : {0.02, 0.2, 1.0}) {
      const SparseGraph g = random_graph(nodes, density, rng);
      const std::size_t edges = g.receivers.size(), cols = 96, stride = 101;
      std::vector<float> features(std::max<std::size_t>(edges, 1) * stride);
      for (float& x : features) x = value(rng);
      std::vector<float> ours(nodes * cols), sorted_ours(nodes * cols), cholmod(nodes * cols), cxsparse(nodes * cols);
      kt.f32_segsum(nodes, cols, features.data(), stride, g.offsets.data(), g.order.data(), ours.data(), cols);
      // The same edges stored receiver-major: a plain segmented sum.
      std::vector<float> grouped(features.size());
      for (std::size_t j = 0; j < edges; ++j) std::copy_n(&features[g.order[j] * stride], stride, &grouped[j * stride]);
      kt.f32_segsum(nodes, cols, grouped.data(), stride, g.offsets.data(), nullptr, sorted_ours.data(), cols);
      bench::SuiteSparseIncidence incidence(nodes, g.receivers);
      incidence.sum_cholmod(features.data(), stride, cols, cholmod.data(), cols);
      incidence.sum_cxsparse(features.data(), stride, cols, cxsparse.data(), cols);
      for (int r = 0; r < nodes; ++r) {
        const double bound = 1e-6 * (g.offsets[r + 1] - g.offsets[r] + 1);  // fp32 sum of values in [-1, 1]
        for (std::size_t c = 0; c < cols; ++c) {
          const std::size_t i = r * cols + c;
          ASSERT_NEAR(ours[i], cholmod[i], bound) << "nodes " << nodes << " density " << density << " receiver " << r;
          ASSERT_NEAR(ours[i], cxsparse[i], bound);
          ASSERT_EQ(ours[i], sorted_ours[i]);  // same rows in the same order: same bits
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Isa, AggregationVsSuiteSparse, ::testing::ValuesIn(test::supported_kernel_isas()),
                         [](const ::testing::TestParamInfo<Isa>& i) { return std::string(isa_name(i.param)); });

}  // namespace
}  // namespace pushgn::kernels
