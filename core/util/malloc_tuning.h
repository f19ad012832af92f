// Keeps large tensor buffers in the process heap instead of fresh mmap()s.
//
// glibc serves every allocation above 32 MiB with its own mmap() and returns it with
// munmap() on free, so each forward over a large batch page-faults its intermediates in
// anew, and page faults are slow in the sandboxes these machines run in. Measured with
// build/bench/smd_model_bench (docs/PERFORMANCE.md): a 48-row STAE forward took 1546 ms with
// the default and 220 ms with this tuning, 12 rows 74 vs 58 ms; the server's batched
// throughput at 16 clients rose 1.6x once all threads shared one arena. The cost is that
// freed heap memory is kept for reuse rather than given back to the system: a server's
// steady working set, which is what a model server wants.
//
//   TuneMallocForLargeTensors();  // first thing in main(), before tensors are allocated
#ifndef SMD_CORE_UTIL_MALLOC_TUNING_H_
#define SMD_CORE_UTIL_MALLOC_TUNING_H_

namespace smd {

// No-op on C libraries other than glibc, and where MALLOC_MMAP_MAX_, MALLOC_TRIM_THRESHOLD_
// or MALLOC_ARENA_MAX are set in the environment (an operator's choice wins).
void TuneMallocForLargeTensors();

}  // namespace smd

#endif  // SMD_CORE_UTIL_MALLOC_TUNING_H_
