// Process-wide malloc settings, applied when libho2 is loaded.
//
// Eigen's matrix products allocate their packing buffers on every call and free
// them after it. With glibc's defaults the freed top of the heap is handed back to
// the kernel (trim threshold) and the next product page-faults the same buffers in
// again: perf showed a quarter of a single-threaded flat MPO learner step in those
// page faults, and bench_learner's mpo_flat_t1 rate rose from about 16-22 to 51-56
// steps/s with the settings below. Keeping freed memory in the process costs at
// most the trim threshold in resident memory.
#include <malloc.h>

namespace {

constexpr int kMmapThreshold = 32 << 20;  // glibc's 64-bit maximum: larger blocks come from the heap
constexpr int kTrimThreshold = 512 << 20;

[[maybe_unused]] const bool kMallocConfigured = [] {
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
  return true;
}();

}  // namespace
