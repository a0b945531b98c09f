// The --bf16 / --int8 flags of every command that runs the model: its arithmetic.
#pragma once

#include "args.hpp"
#include "pushgn/model.hpp"

namespace pushgn::cli {

// Precision::bf16 or int8 when that flag is given, fp32 when neither; throws UsageError for both.
inline Precision parse_precision_flags(const Args& args) {
  if (args.has("bf16") && args.has("int8")) throw UsageError{"--bf16 and --int8: choose one"};
  return args.has("bf16") ? Precision::bf16 : args.has("int8") ? Precision::int8 : Precision::fp32;
}

}  // namespace pushgn::cli
