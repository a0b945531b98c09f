// FMA peak microbenchmark: independent vector multiply-add chains, no memory traffic, on every
// thread at once; what the dense kernels could reach at best on this machine, now.
#pragma once

namespace pushgn::bench {

// GFLOP/s of `threads` threads running multiply-add chains for about `seconds` each: fp32 (the
// widest vfmadd this CPU has) or bf16 (vdpbf16ps); 0 where the CPU has neither.
double fma_gflops(bool bf16, int threads, double seconds);
// The fp32 instruction fma_gflops times, e.g. "vfmadd231ps zmm".
const char* fma_instruction();

}  // namespace pushgn::bench
