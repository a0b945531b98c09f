// MaterialEstimator: cross-entropy search over per-object (ln friction, ln mass), each hypothesis
// scored by predicting every observed push with the batched predictor (docs/material-estimation.md).
#include "pushgn/material_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"
#include "pushgn/random_bits.hpp"
#include "pushgn/shape.hpp"

namespace pushgn {
namespace {

// The v4 data spec's laws (docs/data-spec-v4.md, § 3.1): ln friction and ln density uniform.
constexpr double kFrictionLo = 0.2, kFrictionHi = 1.0;
constexpr double kDensityLo = 100, kDensityHi = 3000;
// The floor on a searched standard deviation (of a logarithm): the search never collapses.
constexpr double kMinSd = 0.02;
// Orientation error in degrees counts 0.1 per squared degree beside squared centimetres.
constexpr double kDegreeWeight = 0.1;
// Each refit moves the search this far from the old mean and sd towards the elites' (smoothed
// cross-entropy updates: a few lucky draws do not collapse the search onto a wrong value).
constexpr double kSmoothing = 0.7;

// A uniform law on [lo, hi] of a logarithm: its mean and standard deviation.
struct LogLaw {
  double lo, hi;
  double mean() const { return 0.5 * (lo + hi); }
  double sd() const { return (hi - lo) / std::sqrt(12.0); }
};

LogLaw friction_law() { return {std::log(kFrictionLo), std::log(kFrictionHi)}; }
LogLaw mass_law(const Object& o) {
  const double v = std::log(volume(o));
  return {v + std::log(kDensityLo), v + std::log(kDensityHi)};
}

// A standard normal draw from two uniform ones (Box-Muller), so that the stream is the same on
// every standard library (std::normal_distribution is not).
double normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - unit_double(rng()), u2 = unit_double(rng());
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void check_options(const MaterialEstimatorOptions& o) {
  if (o.hypotheses < 2 || o.hypotheses > 4096)
    throw Error("material estimator: hypotheses " + std::to_string(o.hypotheses) + " outside [2, 4096]");
  if (o.iterations < 1 || o.iterations > 100)
    throw Error("material estimator: iterations " + std::to_string(o.iterations) + " outside [1, 100]");
  if (o.elites < 1 || o.elites > o.hypotheses)
    throw Error("material estimator: elites " + std::to_string(o.elites) +
                " outside [1, hypotheses = " + std::to_string(o.hypotheses) + "]");
}

// Checks every observation against the first one's objects (count, shapes, sizes) and itself.
void check_observations(std::span<const ObservedPush> observed) {
  if (observed.empty()) throw Error("material estimator: no observed pushes");
  const Scene& first = observed[0].before;
  if (first.objects.empty()) throw Error("material estimator: observation 0 has no objects");
  for (std::size_t k = 0; k < observed.size(); ++k) {
    const ObservedPush& o = observed[k];
    const std::string at = "material estimator: observation " + std::to_string(k);
    (void)validated_push(o.push, at + " push");
    validate_pusher(o.pusher, (at + " pusher").c_str());
    for (const Scene* s : {&o.before, &o.after}) {
      const char* when = s == &o.before ? " before" : " after";
      if (s->objects.size() != first.objects.size()) {
        throw Error(at + when + ": " + std::to_string(s->objects.size()) + " objects, observation 0 has " +
                    std::to_string(first.objects.size()));
      }
      for (std::size_t i = 0; i < s->objects.size(); ++i) {
        const Object& a = s->objects[i];
        validate_object(a, at + when + " object " + std::to_string(i));
        if (a.shape != first.objects[i].shape || a.size != first.objects[i].size) {
          throw Error(at + when + " object " + std::to_string(i) +
                      ": not the object of observation 0 (another shape or size)");
        }
      }
    }
  }
}

}  // namespace

MaterialEstimator::MaterialEstimator(Predictor& predictor, const MaterialEstimatorOptions& options)
    : predictor_(&predictor), options_(options) {
  if (!predictor.model().architecture().material_inputs) {
    throw Error(
        "material estimator: the model has no material inputs (docs/model.md, \"Material inputs\"); "
        "it cannot tell one material from another");
  }
  check_options(options_);
}

MaterialBelief MaterialEstimator::prior(const Object& object) {
  const LogLaw f = friction_law(), m = mass_law(object);
  return {false, std::exp(f.mean()), f.sd(), std::exp(m.mean()), m.sd()};
}

std::vector<MaterialBelief> MaterialEstimator::estimate(std::span<const ObservedPush> observed) {
  check_observations(observed);
  const Scene& reference = observed[0].before;
  const std::size_t n = reference.objects.size(), pushes = observed.size();
  std::vector<MaterialBelief> out(n);
  std::vector<std::size_t> touched;
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = prior(reference.objects[i]);
    for (const ObservedPush& o : observed) {
      const Object &b = o.before.objects[i], &a = o.after.objects[i];
      const double moved =
          std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1], a.position[2] - b.position[2]);
      if (moved >= kMovedDistance || orientation_change(b, a) >= kMovedAngle) out[i].touched = true;
    }
    if (out[i].touched) touched.push_back(i);
  }
  if (touched.empty()) return out;

  // Per touched object: laws, then the search's mean and sd of (ln friction, ln mass).
  const std::size_t t = touched.size(), h_count = static_cast<std::size_t>(options_.hypotheses);
  std::vector<LogLaw> laws(2 * t);
  std::vector<double> mean(2 * t), sd(2 * t);
  for (std::size_t j = 0; j < t; ++j) {
    laws[2 * j] = friction_law();
    laws[2 * j + 1] = mass_law(reference.objects[touched[j]]);
    for (int q = 0; q < 2; ++q) mean[2 * j + q] = laws[2 * j + q].mean(), sd[2 * j + q] = laws[2 * j + q].sd();
  }
  std::vector<double> draws(h_count * 2 * t), score(h_count);
  std::vector<std::size_t> order(h_count);
  for (int iteration = 0; iteration < options_.iterations; ++iteration) {
    std::mt19937_64 rng(options_.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(iteration));
    for (std::size_t h = 0; h < h_count; ++h) {
      for (std::size_t c = 0; c < 2 * t; ++c)
        draws[h * 2 * t + c] = std::clamp(mean[c] + sd[c] * normal(rng), laws[c].lo, laws[c].hi);
    }
    // Every observed push under every hypothesis, one batch: scene h * pushes + k.
    scenes_.resize(h_count * pushes);
    pushes_.resize(h_count * pushes);
    pushers_.resize(h_count * pushes);
    for (std::size_t h = 0; h < h_count; ++h) {
      for (std::size_t k = 0; k < pushes; ++k) {
        Scene& s = scenes_[h * pushes + k];
        s = observed[k].before;
        for (Object& o : s.objects) o.friction.reset(), o.mass.reset();
        for (std::size_t j = 0; j < t; ++j) {
          Object& o = s.objects[touched[j]];
          o.friction = std::exp(draws[h * 2 * t + 2 * j]);
          o.mass = std::exp(draws[h * 2 * t + 2 * j + 1]);
        }
        pushes_[h * pushes + k] = observed[k].push;
        pushers_[h * pushes + k] = observed[k].pusher;
      }
    }
    predictor_->predict(scenes_, pushes_, pushers_, predicted_);
    for (std::size_t h = 0; h < h_count; ++h) {
      double e = 0;
      for (std::size_t k = 0; k < pushes; ++k) {
        const Scene& p = predicted_[h * pushes + k];
        const Scene& a = observed[k].after;
        for (std::size_t i = 0; i < n; ++i) {
          const Vec3 &x = p.objects[i].position, &y = a.objects[i].position;
          const double cm = 100 * std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
          const double deg = orientation_change(a.objects[i], p.objects[i]) * 180 / M_PI;
          e += cm * cm + kDegreeWeight * deg * deg;
        }
      }
      score[h] = e;
    }
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
    const std::size_t elites = static_cast<std::size_t>(options_.elites);
    for (std::size_t c = 0; c < 2 * t; ++c) {
      double s1 = 0, s2 = 0;
      for (std::size_t e = 0; e < elites; ++e) s1 += draws[order[e] * 2 * t + c];
      const double m = s1 / double(elites);
      for (std::size_t e = 0; e < elites; ++e)
        s2 += (draws[order[e] * 2 * t + c] - m) * (draws[order[e] * 2 * t + c] - m);
      mean[c] = kSmoothing * m + (1 - kSmoothing) * mean[c];
      sd[c] = std::max(kMinSd, kSmoothing * std::sqrt(s2 / double(elites)) + (1 - kSmoothing) * sd[c]);
    }
  }
  for (std::size_t j = 0; j < t; ++j) {
    MaterialBelief& b = out[touched[j]];
    b.friction = std::exp(mean[2 * j]);
    b.ln_friction_sd = sd[2 * j];
    b.mass = std::exp(mean[2 * j + 1]);
    b.ln_mass_sd = sd[2 * j + 1];
  }
  return out;
}

}  // namespace pushgn
