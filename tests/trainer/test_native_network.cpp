// The native trainer's network without LibTorch: finite differences in fp64, the fp32 kernel path
// against the fp64 reference, determinism across thread counts, Adam, and the export.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "pushgn/kernels/isa.hpp"
#include "pushgn/kernels/table.hpp"
#include "trainer/native/adam.hpp"
#include "trainer/native/eigen_dense.hpp"
#include "trainer/native/kernel_dense.hpp"
#include "trainer/native/network.hpp"
#include "trainer/native_test_support.hpp"
#include "trainer/trainer.hpp"

namespace pushgn::train::native {
namespace {

using test::max_abs;
using test::native_batch;

// Parameters copied (and rounded) from one network into another of the same shape.
template <class To, class From>
void copy_parameters(Network<To>& to, const Network<From>& from) {
  ASSERT_EQ(to.parameters().size(), from.parameters().size());
  for (std::size_t i = 0; i < from.parameters().size(); ++i) to.parameters()[i] = To(from.parameters()[i]);
}

// Gradients compared per parameter array (weight, bias, gamma, beta of every layer) relative to
// the largest gradient of the array; arrays with no gradient to speak of (the biases before a batch
// norm, whose gradient is zero up to rounding) relative to the largest gradient overall.
template <class A, class B>
void expect_same_gradients(const Network<A>& a, const Network<B>& b, double tolerance, const char* what) {
  const double overall = max_abs(b.gradients());
  ASSERT_GT(overall, 0);
  for (int m = 0; m < kMlpCount; ++m) {
    for (std::size_t l = 0; l < b.layers(static_cast<MlpId>(m)).size(); ++l) {
      const LayerSlots& s = b.layers(static_cast<MlpId>(m))[l];
      const std::size_t io = std::size_t(s.in) * s.out, so = std::size_t(s.sets) * s.out;
      struct Part {
        const char* name;
        std::size_t offset, size;
      };
      std::vector<Part> parts = {{"weight", s.weight, io}, {"bias", s.bias, std::size_t(s.out)}};
      if (s.batch_norm) {
        parts.push_back({"gamma", s.gamma, so});
        parts.push_back({"beta", s.beta, so});
      }
      for (const Part& p : parts) {
        double scale = 0, worst = 0;
        for (std::size_t i = 0; i < p.size; ++i) {
          scale = std::max(scale, std::abs(double(b.gradients()[p.offset + i])));
          worst = std::max(worst, std::abs(double(a.gradients()[p.offset + i]) - double(b.gradients()[p.offset + i])));
        }
        const double ref = scale > 1e-6 * overall ? scale : overall;
        EXPECT_LE(worst / ref, tolerance) << what << ": " << mlp_name(static_cast<MlpId>(m)) << " layer " << l << " "
                                          << p.name << " (largest gradient " << scale << ")";
      }
    }
  }
}

// The loss's central difference in parameter i (step h); the parameter is restored.
double central_difference(Network<double>& net, const PushBatch& batch, std::size_t i, double h) {
  const double p = net.parameters()[i];
  net.parameters()[i] = p + h;
  const double up = net.train_step(batch);
  net.parameters()[i] = p - h;
  const double down = net.train_step(batch);
  net.parameters()[i] = p;
  return (up - down) / (2 * h);
}

class NativeNetworkAggregation : public ::testing::TestWithParam<Aggregation> {};

TEST_P(NativeNetworkAggregation, GradientsMatchFiniteDifferencesInDouble) {
  Normalisation norm;
  const PushBatch batch = native_batch({1, 3, 2, 4, 1, 2}, 11, &norm);
  Architecture arch = test::tiny_architecture();
  arch.aggregation = GetParam();
  Network<double> net(arch, norm, std::make_unique<EigenDense<double>>());
  net.initialise(5);
  // Move gamma and beta away from 1 and 0 so that their gradients are generic.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (double& p : net.parameters()) p += jitter(rng);
  net.train_step(batch);
  const std::vector<double> grad(net.gradients().begin(), net.gradients().end());
  const double h = 1e-6, scale = max_abs(grad);
  ASSERT_GT(scale, 0);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < net.parameters().size(); ++i) {
    EXPECT_NEAR(grad[i], central_difference(net, batch, i, h), 1e-6 * scale + 1e-9) << "parameter " << i;
    ++checked;
  }
  EXPECT_GT(checked, 500u);
}

// The shape and material groups reach the gradients as the object group does: finite differences
// on a batch with cylinders and told, partly told and unknown material.
TEST(NativeNetwork, ShapeAndMaterialInputGradientsMatchFiniteDifferences) {
  Normalisation norm;
  PushBatch batch = native_batch({2, 3, 1, 4}, 12, &norm);
  test::add_shapes_and_material(batch, norm, 8);
  Architecture arch = test::tiny_architecture();
  arch.set_shape_inputs(true);
  arch.set_material_inputs(true);
  Network<double> net(arch, norm, std::make_unique<EigenDense<double>>());
  net.initialise(6);
  net.train_step(batch);
  const std::vector<double> grad(net.gradients().begin(), net.gradients().end());
  const double h = 1e-6, scale = max_abs(grad);
  ASSERT_GT(scale, 0);
  // The node encoder's first layer holds every input column's weights: check it whole.
  const LayerSlots& first = net.layers(kEncoderNode)[0];
  ASSERT_EQ(first.in, kNodeFeatures + kShapeFeatures + kMaterialFeatures);
  for (std::size_t i = first.weight; i < first.weight + std::size_t(first.in) * first.out; ++i) {
    EXPECT_NEAR(grad[i], central_difference(net, batch, i, h), 1e-6 * scale + 1e-9) << "parameter " << i;
  }
  // A material column changes the loss: the network reads it.
  const double before = net.train_step(batch);
  batch.materials[0] += 1.0f;
  EXPECT_NE(net.train_step(batch), before);
}

INSTANTIATE_TEST_SUITE_P(NativeNetwork, NativeNetworkAggregation,
                         ::testing::Values(Aggregation::sum, Aggregation::mean),
                         [](const ::testing::TestParamInfo<Aggregation>& i) {
                           return std::string(i.param == Aggregation::mean ? "mean" : "sum");
                         });

// The three products of KernelDense, on every ISA, against EigenDense in double: widths that are
// and are not multiples of the tiles, bias or none, overwrite or accumulate, long k.
TEST(NativeNetwork, KernelDenseProductsMatchEigen) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (kernels::Isa isa : {kernels::Isa::scalar, kernels::Isa::avx2, kernels::Isa::avx512}) {
    if (!kernels::isa_supported(isa)) continue;
    KernelDense fast(2, kernels::kernel_table(isa));
    EigenDense<double> ref;
    for (const auto& [rows, in, out] : std::vector<std::array<std::size_t, 3>>{
             {1, 3, 64}, {9, 15, 15}, {700, 96, 128}, {1300, 64, 3}, {37, 352, 96}}) {
      for (const bool bias_on : {false, true}) {
        for (const bool accumulate : {false, true}) {
          SCOPED_TRACE(::testing::Message() << kernels::isa_name(isa) << " rows " << rows << " in " << in << " out "
                                            << out << " bias " << bias_on << " accumulate " << accumulate);
          auto values = [&](std::size_t n) {
            std::vector<double> v(n);
            for (double& x : v) x = float(u(rng));
            return v;
          };
          const std::vector<double> x = values(rows * in), w = values(out * in), b = values(out),
                                    dy = values(rows * out), y0 = values(rows * out), dx0 = values(rows * in),
                                    dw0 = values(out * in);
          auto as_float = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
          std::vector<double> y = y0, dx = dx0, dw = dw0;
          std::vector<float> yf = as_float(y0), dxf = as_float(dx0), dwf = as_float(dw0);
          const std::vector<float> xf = as_float(x), wf = as_float(w), bf = as_float(b), dyf = as_float(dy);
          ref.forward(rows, in, out, x.data(), in, w.data(), in, bias_on ? b.data() : nullptr, y.data(), out,
                      accumulate);
          fast.forward(rows, in, out, xf.data(), in, wf.data(), in, bias_on ? bf.data() : nullptr, yf.data(), out,
                       accumulate);
          ref.backward_data(rows, in, out, dy.data(), out, w.data(), in, dx.data(), in, accumulate);
          fast.backward_data(rows, in, out, dyf.data(), out, wf.data(), in, dxf.data(), in, accumulate);
          ref.backward_weight(rows, in, out, dy.data(), out, x.data(), in, dw.data(), in);
          fast.backward_weight(rows, in, out, dyf.data(), out, xf.data(), in, dwf.data(), in);
          auto check = [](const std::vector<double>& want, const std::vector<float>& got, double k, const char* what) {
            for (std::size_t i = 0; i < want.size(); ++i) {
              ASSERT_NEAR(got[i], want[i], 2e-6 * (k + 2)) << what << " element " << i;
            }
          };
          check(y, yf, double(in), "forward");
          check(dx, dxf, double(out), "backward_data");
          check(dw, dwf, double(rows), "backward_weight");
        }
      }
    }
  }
}

TEST(NativeNetwork, KernelPathMatchesTheDoubleReference) {
  Normalisation norm;
  const PushBatch batch = native_batch({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 22, &norm);
  Network<double> reference(canonical_paper(), norm, std::make_unique<EigenDense<double>>());
  reference.initialise(7);
  {
    // Generic batch-norm scales and offsets and larger biases, as trained weights have.
    std::mt19937_64 rng(8);
    for (double& p : reference.parameters()) p = double(float(p + 0.4 * (double(rng() >> 11) * 0x1.0p-53 - 0.5)));
  }
  const double want = reference.train_step(batch);
  for (kernels::Isa isa : {kernels::Isa::scalar, kernels::Isa::avx2, kernels::Isa::avx512}) {
    if (!kernels::isa_supported(isa)) continue;
    Network<float> fast(canonical_paper(), norm, std::make_unique<KernelDense>(2, kernels::kernel_table(isa)));
    copy_parameters(fast, reference);
    const double loss = fast.train_step(batch);
    EXPECT_NEAR(loss, want, 1e-5 * want) << kernels::isa_name(isa);
    expect_same_gradients(fast, reference, 2e-3, kernels::isa_name(isa));
  }
}

TEST(NativeNetwork, SameBytesForOneAndTwoThreads) {
  Normalisation norm;
  const PushBatch batch = native_batch({2, 5, 3, 1, 4, 9, 2, 3, 5, 5, 1, 4}, 13, &norm);
  auto run = [&](int threads) {
    Network<float> net(canonical_paper(), norm, std::make_unique<KernelDense>(threads));
    net.initialise(9);
    Adam<float> adam(net.parameters().size());
    for (int step = 0; step < 3; ++step) {
      net.train_step(batch);
      adam.step(net.parameters(), net.gradients(), 1e-3, 1.0);
    }
    std::vector<float> out(net.parameters().begin(), net.parameters().end());
    out.insert(out.end(), net.running_statistics().begin(), net.running_statistics().end());
    return out;
  };
  const std::vector<float> one = run(1), two = run(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float)));
}

TEST(NativeNetwork, OneObjectGraphsHaveNoEdgesAndStillTrain) {
  Normalisation norm;
  const PushBatch batch = native_batch({1, 1, 1}, 14, &norm);
  ASSERT_EQ(batch.total_edges(), 0);
  Network<double> net(test::tiny_architecture(), norm, std::make_unique<EigenDense<double>>());
  const double loss = net.train_step(batch);
  EXPECT_TRUE(std::isfinite(loss));
  // No edges: the edge MLPs get no gradient, the node path does.
  const LayerSlots& edge_enc = net.layers(kEncoderEdge)[0];
  for (int i = 0; i < edge_enc.in * edge_enc.out; ++i) EXPECT_EQ(net.gradients()[edge_enc.weight + i], 0.0);
  const LayerSlots& node_enc = net.layers(kEncoderNode)[0];
  double sum = 0;
  for (int i = 0; i < node_enc.in * node_enc.out; ++i) sum += std::abs(net.gradients()[node_enc.weight + i]);
  EXPECT_GT(sum, 0);
}

TEST(NativeNetwork, RejectsBatchesTooSmallForBatchNorm) {
  Normalisation norm;
  const PushBatch batch = native_batch({3}, 15, &norm);
  Network<double> net(test::tiny_architecture(), norm, std::make_unique<EigenDense<double>>());
  EXPECT_THROW(net.train_step(batch), Error);
}

TEST(NativeNetwork, ExportFoldsBatchNormIntoAModelThatLoads) {
  Normalisation norm;
  const PushBatch batch = native_batch({2, 3, 4}, 16, &norm);
  Network<float> net(canonical_paper(), norm, std::make_unique<KernelDense>(1));
  net.train_step(batch);  // moves the running statistics
  const ModelParams p = net.export_params("{}");
  EXPECT_EQ(p.arch.box_frames, BoxFrames::canonical);
  // The encoder's first layer: scale = gamma / sqrt(var + eps), shift = scale (b - mean) + beta.
  const LayerSlots& s = net.layers(kEncoderNode)[0];
  ASSERT_TRUE(s.batch_norm);
  const double var = net.running_statistics()[s.running_var], mean = net.running_statistics()[s.running_mean];
  EXPECT_NE(mean, 0.0);
  const double scale = net.parameters()[s.gamma] / std::sqrt(var + kBatchNormEps);
  EXPECT_NEAR(p.mlps[kEncoderNode][0].scale[0], scale, 1e-6 * std::abs(scale));
  EXPECT_NEAR(p.mlps[kEncoderNode][0].shift[0], scale * (net.parameters()[s.bias] - mean) + net.parameters()[s.beta],
              1e-5);
  EXPECT_NO_THROW(Model{p});
}

TEST(Adam, MatchesTheTorchUpdateRuleByHand) {
  // Two steps on one parameter, written out: m, v, bias corrections, eps outside the root.
  Adam<double> adam(1);
  std::vector<double> p = {1.0};
  const double lr = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  double m = 0, v = 0, want = 1.0;
  for (int t = 1; t <= 2; ++t) {
    const double g = t == 1 ? 0.5 : -2.0;
    const std::vector<double> grad = {g};
    adam.step(p, grad, lr);
    m = b1 * m + (1 - b1) * g;
    v = b2 * v + (1 - b2) * g * g;
    want -= lr / (1 - std::pow(b1, t)) * m / (std::sqrt(v) / std::sqrt(1 - std::pow(b2, t)) + eps);
    EXPECT_NEAR(p[0], want, 1e-15);
  }
}

TEST(Adam, ClipsTheGlobalNorm) {
  Adam<double> clipped(2), scaled(2);
  std::vector<double> a = {0, 0}, b = {0, 0};
  const std::vector<double> g = {3, 4};  // norm 5
  const std::vector<double> g_unit = {3.0 / (5 + 1e-6), 4.0 / (5 + 1e-6)};
  EXPECT_DOUBLE_EQ(clipped.step(a, g, 0.01, 1.0), 5.0);
  scaled.step(b, g_unit, 0.01);
  EXPECT_DOUBLE_EQ(a[0], b[0]);
  EXPECT_DOUBLE_EQ(a[1], b[1]);
}

}  // namespace
}  // namespace pushgn::train::native
