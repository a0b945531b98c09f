// FMA peak microbenchmark: independent vector multiply-add chains, no memory traffic, on every
// thread at once; what the dense kernels could reach at best on this machine, now.
#pragma once

namespace pushgn::bench {

// GFLOP/s of `threads` threads running multiply-add chains for about `seconds` each: fp32 (the
// widest vfmadd this CPU has) or bf16 (vdpbf16ps); 0 where the CPU has neither. With cpu_clock
// each thread is timed by its own CPU time (time slices lost to other processes not counted).
double fma_gflops(bool bf16, int threads, double seconds, bool cpu_clock = false);
// Seconds on the calling thread's CPU-time clock (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();
// The fp32 instruction fma_gflops times, e.g. "vfmadd231ps zmm".
const char* fma_instruction();

}  // namespace pushgn::bench
