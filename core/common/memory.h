#pragma once
// The process's memory use, for the timing reports (report.json, the CLI's summaries).

namespace umf {

/// Peak resident set size of this process in MB (VmHWM of /proc/self/status; 0 if unknown).
double peakRssMb();

/// Resident set size of this process now in MB (VmRSS of /proc/self/status; 0 if unknown).
double currentRssMb();

/// Gives the heap's free pages back to the system (glibc's malloc_trim). After a pass whose
/// large transient buffers were freed among long-lived ones, their pages otherwise stay
/// resident.
void releaseFreeMemory();

/// Makes the heap keep the pages it frees (no trimming, no separate mappings below 32 MiB) until
/// releaseFreeMemory. Every pass reads scans into buffers of a few hundred kB, frees them and
/// allocates the next: by default each such free gives the pages back and the next allocation
/// faults them in again, which on the virtual machines measured cost as much system time as the
/// work (checkpoint evaluation of the survey 7.0 → 2.7 s; docs/benchmarks.md). Called first in
/// main(); a no-op where the allocator is not glibc's.
void keepFreedMemoryForReuse();

}  // namespace umf
