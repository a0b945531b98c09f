// FMA peak microbenchmark: independent vector multiply-add chains, no memory traffic, on every
// thread at once; what the dense kernels could reach at best on this machine, now.
#pragma once

namespace pushgn::bench {

struct Peak {
  double fp32_gflops = 0;  // vfmadd (widest vectors this CPU has), all threads together
  double bf16_gflops = 0;  // vdpbf16ps, 0 without AVX512_BF16
  const char* fp32_instruction = "";
};

// Best of `repeats` runs of about `seconds` each on `threads` threads.
Peak measure_peak(int threads, double seconds, int repeats);

}  // namespace pushgn::bench
