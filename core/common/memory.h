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

}  // namespace umf
