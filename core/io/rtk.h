#pragma once
// RTK / GNSS fixes from rtk.csv or raw NMEA 0183 (GGA + GST + ZDA/RMC), on the GNSS clock.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/geo.h"
#include "io/time_base.h"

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
  int dropped_out_of_range = 0;    ///< latitude, longitude or height outside the Earth
  int dropped_unknown_fix = 0;     ///< fix codes outside FixType (dead reckoning, manual, ...)
  int dropped_time_glitch = 0;     ///< epochs out of order with their neighbours
  int sigma_floored = 0;           ///< sigmas <= 0 or below kMinRtkSigmaM raised to it
  TimeBase time_base;              ///< what the file's times are, as far as it tells
  /// What was assumed about the time base, when the file does not say (empty: it does); the
  /// caller shows it unless session.json declares the base.
  std::string time_base_assumed;
  std::vector<std::string> warnings;
};

/// Smallest sigma believed; a receiver reporting 0 or 1 mm would pin the solution.
constexpr double kMinRtkSigmaM = 0.005;
/// |height| above this is not a UAV flight on Earth (a wrong column or unit).
constexpr double kMaxRtkHeightM = 10000.0;

/// Screens one sample before it is kept: true to keep it. Counts each reason for dropping it
/// in `result`; a sigma <= 0 or below kMinRtkSigmaM is raised to the floor and counted.
bool admitRtkSample(RtkSample& sample, RtkReadResult& result);
/// Appends one warning per non-zero count of `result`, naming `path`.
void warnRtkDrops(const std::string& path, RtkReadResult& result);
/// Keeps the longest run of strictly increasing times (in file order) and drops the rest as
/// time glitches: one epoch jumping ahead costs that epoch, not every later fix.
void dropTimeGlitches(RtkReadResult& result);

/// `enu_origin` is needed when the file has e,n,u columns instead of lat,lon,alt.
Expected<RtkReadResult> readRtkCsv(const std::string& path,
                                   const std::optional<Geodetic>& enu_origin = std::nullopt,
                                   const RtkSigmaTable& table = {});
Expected<RtkReadResult> readNmea(const std::string& path, const RtkSigmaTable& table = {});

Expected<void> writeRtkCsv(const std::string& path, const std::vector<RtkSample>& samples);

/// A receiver log's solutions by type, as shares of every logged epoch (DGNSS counts as single).
struct FixShares {
  size_t epochs = 0;
  double fixed = 0.0, floating = 0.0, single = 0.0;
};
FixShares fixShares(const std::vector<RtkSample>& samples);

/// True when the NMEA sentence's `*hh` checksum matches (XOR of the bytes between $ and *).
bool nmeaChecksumOk(const std::string& sentence);

}  // namespace umf::io
