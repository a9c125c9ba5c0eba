#pragma once
// The process's memory use, for the timing reports (report.json, the CLI's summaries).

namespace umf {

/// Peak resident set size of this process in MB (VmHWM of /proc/self/status; 0 if unknown).
double peakRssMb();

/// Resident set size of this process now in MB (VmRSS of /proc/self/status; 0 if unknown).
double currentRssMb();

}  // namespace umf
