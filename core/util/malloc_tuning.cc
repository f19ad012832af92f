#include "core/util/malloc_tuning.h"

#include <cstdlib>
#include <initializer_list>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace smd {

void TuneMallocForLargeTensors() {
#if defined(__GLIBC__)
  for (const char* variable : {"MALLOC_MMAP_MAX_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_ARENA_MAX"}) {
    if (std::getenv(variable) != nullptr) return;
  }
  mallopt(M_MMAP_MAX, 0);              // every block from the heap, reused after free
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // keep up to 1 GiB of free heap instead of trimming
  // One arena for all threads: a thread's own arena lives in 64 MiB mmap()ed heaps that
  // glibc shrinks as soon as their top is free, which brings the page faults back for
  // work on threads other than main (the server's denoising loop).
  mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace smd
