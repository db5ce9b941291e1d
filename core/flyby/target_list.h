#pragma once
// Target lists: the text form of a set of flyby targets (ogns's own small
// CSV format, e.g. tests/data/targets/cities23.csv), parsed strictly.
//
//   # comment lines and blank lines are ignored
//   name,lat_deg,lon_deg,height_m,min_elevation_deg,min_sun_elevation_deg   <- optional header
//   Halifax,44.6488,-63.5752,0,,
//   Rio de Janeiro,-22.9068,-43.1729
//
// Columns: name (non-empty, unique, no comma), geodetic latitude [deg,
// -90..90, north positive], longitude [deg, -180..360, east positive; > 180
// is taken as 360 west], then optional height above the WGS-84 ellipsoid
// [m, default 0], elevation mask [deg, 0..90, empty = the default passed in],
// and the minimum Sun elevation at the target for daylight passes [deg,
// -90..90, empty = no condition]. Every deviation is Error(kParse) naming
// source:line:column and the field. Pure: the caller reads the file.

#include <string>
#include <string_view>
#include <vector>

#include "core/flyby/target.h"

namespace ogns {

// `default_min_elevation_rad` applies to rows whose mask column is empty or absent.
std::vector<Target> parseTargetList(std::string_view text, const std::string& source,
                                    double default_min_elevation_rad = 0.0);

// The same format back (header line included), shortest round-trip decimals.
std::string formatTargetList(const std::vector<Target>& targets);

}  // namespace ogns
