// From public PredictorOptions to an executor configuration: thread count, ISA ($PUSHGN_ISA,
// CPUID) and precision.
#pragma once

#include "exec/executor.hpp"
#include "pushgn/model.hpp"

namespace pushgn::detail {

// The environment variable that forces an ISA when PredictorOptions::isa is automatic.
inline constexpr const char* kIsaEnvironment = "PUSHGN_ISA";

// Resolves `options` in place (threads >= 1, isa a concrete level) and returns the executor
// configuration; throws Error for a negative thread count, an unknown $PUSHGN_ISA or an ISA
// this CPU lacks.
ExecutorConfig resolve_options(PredictorOptions& options);

}  // namespace pushgn::detail
