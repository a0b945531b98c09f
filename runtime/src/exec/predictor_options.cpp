// Option resolution (see predictor_options.hpp) and the public ISA queries.
#include "exec/predictor_options.hpp"

#include <cstdlib>
#include <string>
#include <thread>

#include "pushgn/graph.hpp"

namespace pushgn {
namespace {

constexpr int kMaxThreads = 1024;

kernels::Isa to_kernels(Isa isa) {
  switch (isa) {
    case Isa::avx2:
      return kernels::Isa::avx2;
    case Isa::avx512:
      return kernels::Isa::avx512;
    case Isa::avx512bf16:
      return kernels::Isa::avx512bf16;
    default:
      return kernels::Isa::scalar;
  }
}

Isa from_kernels(kernels::Isa isa) {
  switch (isa) {
    case kernels::Isa::avx2:
      return Isa::avx2;
    case kernels::Isa::avx512:
      return Isa::avx512;
    case kernels::Isa::avx512bf16:
      return Isa::avx512bf16;
    default:
      return Isa::scalar;
  }
}

}  // namespace

Isa best_isa() { return from_kernels(kernels::best_isa()); }

const char* isa_name(Isa isa) { return isa == Isa::automatic ? "automatic" : kernels::isa_name(to_kernels(isa)); }

const char* precision_name(Precision precision) {
  return precision == Precision::bf16 ? "bf16" : precision == Precision::int8 ? "int8" : "fp32";
}

std::string cpu_feature_names() { return kernels::cpu_feature_names(kernels::cpu_features()); }

namespace detail {

ExecutorConfig resolve_options(PredictorOptions& o) {
  if (o.threads < 0 || o.threads > kMaxThreads) {
    throw Error("predictor options: threads is " + std::to_string(o.threads) + ", must be in [0, " +
                std::to_string(kMaxThreads) + "]");
  }
  if (o.max_objects < 1 || o.max_objects > kMaxObjects) {
    throw Error("predictor options: max_objects is " + std::to_string(o.max_objects) + ", must be in [1, " +
                std::to_string(kMaxObjects) + "] (kMaxObjects)");
  }
  if (o.max_batch_bytes == 0) throw Error("predictor options: max_batch_bytes is 0, must be > 0");
  validate_pusher(o.pusher, "predictor options: pusher");
  if (o.caller_pool.parallel_for != nullptr) {
    if (o.caller_pool.concurrency < 1 || o.caller_pool.concurrency > kMaxThreads) {
      throw Error("predictor options: caller_pool.concurrency is " + std::to_string(o.caller_pool.concurrency) +
                  ", must be in [1, " + std::to_string(kMaxThreads) + "]");
    }
    o.threads = o.caller_pool.concurrency;
  }
  if (o.threads == 0) o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.precision != Precision::fp32 && o.precision != Precision::bf16 && o.precision != Precision::int8) {
    throw Error("predictor options: unknown precision " + std::to_string(static_cast<unsigned>(o.precision)));
  }
  if (o.isa == Isa::automatic) {
    const char* env = std::getenv(kIsaEnvironment);
    kernels::Isa forced;
    if (env == nullptr || *env == '\0') {
      o.isa = best_isa();
    } else if (kernels::parse_isa(env, forced)) {
      o.isa = from_kernels(forced);
    } else {
      throw Error(std::string(kIsaEnvironment) + "=" + env +
                  ": unknown ISA (expected scalar, avx2, avx512 or avx512bf16)");
    }
  }
  if (o.isa != Isa::scalar && o.isa != Isa::avx2 && o.isa != Isa::avx512 && o.isa != Isa::avx512bf16) {
    throw Error("predictor options: unknown isa " + std::to_string(static_cast<unsigned>(o.isa)));
  }
  if (!kernels::isa_supported(to_kernels(o.isa))) {
    throw Error(std::string("predictor options: this CPU does not support ") + isa_name(o.isa) +
                " (best: " + isa_name(best_isa()) + ")");
  }
  ExecutorConfig c;
  c.isa = to_kernels(o.isa);
  c.precision = o.precision;
  c.threads = o.threads;
  c.caller_pool = o.caller_pool;
  return c;
}

}  // namespace detail
}  // namespace pushgn
