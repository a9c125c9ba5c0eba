#pragma once
// RTK / GNSS fixes from rtk.csv or raw NMEA 0183 (GGA + GST + ZDA/RMC), on the GNSS clock.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/geo.h"

namespace umf::io {

/// NMEA GGA quality codes.
enum class FixType : int { Invalid = 0, Single = 1, Dgnss = 2, RtkFixed = 4, RtkFloat = 5 };

struct RtkSample {
  double t_s = 0.0;        ///< GNSS clock, seconds (NMEA: UTC Unix seconds)
  Geodetic position;       ///< WGS84, ellipsoidal height
  double sigma_h_m = 0.0;  ///< reported 1-σ per horizontal axis
  double sigma_v_m = 0.0;  ///< reported 1-σ vertical
  FixType fix = FixType::RtkFixed;
  bool sigma_reported = true;  ///< false: sigma taken from the fix-type table
};

/// Sigma by fix type for receivers that report none (DJI NavSatFix, GGA without GST).
struct RtkSigmaTable {
  double fixed_h_m = 0.02, fixed_v_m = 0.03;
  double float_h_m = 0.3, float_v_m = 0.5;
  double dgnss_h_m = 0.5, dgnss_v_m = 1.0;
  double single_h_m = 1.5, single_v_m = 3.0;
  void apply(RtkSample& sample) const;
};

struct RtkReadResult {
  std::vector<RtkSample> samples;  ///< time-ordered, fix > 0, finite
  int dropped_invalid = 0;         ///< rows / fixes with quality 0 or non-finite values
  int bad_checksums = 0;           ///< NMEA sentences skipped for a checksum mismatch
  std::vector<std::string> warnings;
};

/// `enu_origin` is needed when the file has e,n,u columns instead of lat,lon,alt.
Expected<RtkReadResult> readRtkCsv(const std::string& path,
                                   const std::optional<Geodetic>& enu_origin = std::nullopt,
                                   const RtkSigmaTable& table = {});
Expected<RtkReadResult> readNmea(const std::string& path, const RtkSigmaTable& table = {});

Expected<void> writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples);

/// True when the NMEA sentence's `*hh` checksum matches (XOR of the bytes between $ and *).
bool nmeaChecksumOk(const std::string& sentence);

}  // namespace umf::io
