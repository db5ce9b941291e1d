#pragma once
// File inputs shared by `ogns flybys`, `ogns plan`, `ogns tle-fit` and
// `ogns ogns-sim`: element sets (TLE / OMM, detected from the content),
// target lists, orbit files (SP3, GNV1B, truth CSV) as ephemerides, and the
// time arguments of the command line. Reading and parsing only; the
// algorithms are in core/.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/flyby/sampled_ephemeris.h"
#include "core/flyby/target.h"
#include "core/sgp4/mean_elements.h"
#include "core/time/instant.h"

namespace ogns::server::flyby {

// Every element set of a TLE (2/3-line) or OMM (KVN, XML, CSV, JSON) file.
// Throws Error(kParse) naming file:line, Error(kUnprocessable) when empty.
std::vector<sgp4::MeanElements> readElementSets(const std::string& path);

// The target list (core/flyby/target_list.h format); `mask_deg` (when >= 0)
// is the mask for rows without their own, `sun_deg` (when set) a Sun
// condition for rows without one.
std::vector<Target> readTargets(const std::string& path, double mask_deg = 0.0);

// A target given on the command line: "Name:lat,lon[,height]" (degrees, m).
Target parseTargetArgument(const std::string& text, double mask_deg);

// An orbit file as an ephemeris: SP3 (the satellite `sat`, e.g. "L09"; the
// only or first LEO satellite when empty), GRACE GNV1B (Earth-fixed), or a
// truth CSV (d/m/yyyy,hh:mm:ss,X,Y,Z,Vx,Vy,Vz), detected from the content.
std::unique_ptr<SampledEphemeris> readOrbitFile(const std::string& path, const std::string& sat = "");

// Position fixes (with velocities where present) from an `ogns sps` solution
// CSV (columns named in its header line: gps_week, gps_tow_s, x_m, y_m, z_m,
// vx_mps, vy_mps, vz_mps, quality). Rows without a position are skipped;
// rows whose quality is raim_failed or no_solution are skipped unless
// `keep_unvalidated`; both are counted. Throws Error(kParse) naming
// file:line:column for a malformed row.
struct PositionFix {
  Instant t;
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> v_itrf_mps;
};
struct FixFile {
  std::vector<PositionFix> fixes;
  std::size_t rows = 0;
  std::size_t without_position = 0;
  std::size_t rejected_quality = 0;
};
FixFile readSpsFixes(const std::string& path, bool keep_unvalidated = false);

// Times on the command line: ISO 8601 UTC ("2007-03-21T00:00:00Z") or a GPS
// calendar reading with the suffix GPST ("2007-03-21T00:00:00 GPST" or
// "2007-03-21 00:00:00GPST"). Throws Error(kInvalidArgument) naming `option`.
Instant parseTimeArgument(const std::string& text, const std::string& option);

// Whole text of a (plain or gzip) file.
std::string readTextFile(const std::string& path);

}  // namespace ogns::server::flyby
