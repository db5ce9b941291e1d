#pragma once
// The indexed read queries the algorithms depend on, as named constants, so
// the stores run exactly this text and tests/storage/query_plan_test.cpp can
// check with EXPLAIN QUERY PLAN that each one uses its index (a full scan of
// a year of observations would still "work", only 1000x slower).
//
// All SQL in storage/ is constant text with '?' parameters; nothing is ever
// assembled from input (tests/storage/sql_constant_test.cpp checks the
// sources).

#include <vector>

namespace ogns::storage::queries {

// Observations of one satellite, t0 <= t < t1, in time order.
inline constexpr const char* kObservationsOfSatelliteInWindow =
    "SELECT file_id, type_set_id, flag, rcv_clock_offset_s, data FROM obs_epochs "
    "WHERE satellite_id = ?1 AND t_gps >= ?2 AND t_gps < ?3 ORDER BY t_gps";

// GPS broadcast records whose fit interval [valid_from, valid_to] intersects
// [t0, t1] (t0 = t1: "valid at t"). ?3 is the longest fit interval held
// (span_limits), which turns the interval test into a range on valid_from.
inline constexpr const char* kEphemeridesValidInWindow =
    "SELECT file_id, prn, toe_gps, iode, toc_gps, af0_s, af1_sps, af2_sps2, iodc, tgd_s, ura_m, health, week, "
    "l2_codes, l2p_flag, toe_sow, sqrt_a, e, m0_rad, delta_n_radps, omega0_rad, i0_rad, omega_rad, "
    "omega_dot_radps, idot_radps, cuc_rad, cus_rad, crc_m, crs_m, cic_rad, cis_rad, transmission_gps, "
    "fit_interval_h, source_line FROM gps_ephemerides "
    "WHERE valid_from_gps >= ?1 - ?3 AND valid_from_gps <= ?2 AND valid_to_gps >= ?1 "
    "ORDER BY valid_from_gps";

// Precise orbit samples of every satellite with t0 <= t <= t1, in time order
// (index order; PreciseOrbit keeps each satellite's series sorted).
inline constexpr const char* kPreciseOrbitInWindow =
    "SELECT file_id, sat, t_gps, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps FROM precise_orbit_samples "
    "WHERE t_gps >= ?1 AND t_gps <= ?2 ORDER BY t_gps";

// Precise clock samples of one source ('sp3' | 'clock') with t0 <= t <= t1.
inline constexpr const char* kPreciseClockInWindow =
    "SELECT file_id, sat, t_gps, bias_s, drift_sps FROM precise_clock_samples "
    "WHERE source = ?1 AND t_gps >= ?2 AND t_gps <= ?3 ORDER BY t_gps";

// Truth states of a satellite with t0 <= t <= t1.
inline constexpr const char* kTruthOfSatelliteInWindow =
    "SELECT file_id, t_gps, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps FROM truth_states "
    "WHERE satellite_id = ?1 AND t_gps >= ?2 AND t_gps <= ?3 ORDER BY t_gps";

// The latest element set of a NORAD id with epoch <= t.
#define OGNS_ELEMENT_SET_COLUMNS                                                                                    \
  "id, file_id, norad_id, epoch_jd, epoch_jd_frac, classification, international_designator, object_name, "         \
  "mean_motion_rev_per_day, eccentricity, inclination_deg, raan_deg, arg_perigee_deg, mean_anomaly_deg, "           \
  "bstar_per_earth_radius, mean_motion_dot, mean_motion_ddot, ephemeris_type, element_set_number, "                 \
  "revolution_number, syntax, line1, line2"
inline constexpr const char* kLatestElementSetBefore =
    "SELECT " OGNS_ELEMENT_SET_COLUMNS " FROM element_sets WHERE norad_id = ?1 AND epoch_gps <= ?2 "
    "ORDER BY epoch_gps DESC LIMIT 1";

// Every element set of a NORAD id with t0 <= epoch <= t1.
inline constexpr const char* kElementSetHistory =
    "SELECT " OGNS_ELEMENT_SET_COLUMNS " FROM element_sets WHERE norad_id = ?1 AND epoch_gps >= ?2 AND epoch_gps <= ?3 "
    "ORDER BY epoch_gps";
// The element sets of a NORAD id after a cursor id, in id order (paged history).
inline constexpr const char* kElementSetsOfObject =
    "SELECT " OGNS_ELEMENT_SET_COLUMNS " FROM element_sets WHERE norad_id = ?1 AND id > ?2 ORDER BY id LIMIT ?3";
#undef OGNS_ELEMENT_SET_COLUMNS

// States of an OD run with t0 <= t <= t1.
inline constexpr const char* kStatesOfRunInWindow =
    "SELECT t_gps, x_itrf_m, y_itrf_m, z_itrf_m, vx_itrf_mps, vy_itrf_mps, vz_itrf_mps, clock_bias_s, "
    "sigma_position_m, satellites_used, protection_level_m FROM od_states WHERE run_id = ?1 AND t_gps >= ?2 AND t_gps <= ?3 "
    "ORDER BY t_gps";

// Flybys of a target overlapping [t0, t1] (set >= t0 and rise <= t1); ?3 is
// the longest flyby held (span_limits).
inline constexpr const char* kFlybysOfTargetInWindow =
    "SELECT id, run_id, target_id, rise_gps, culmination_gps, set_gps, max_elevation_rad, starts_at_window, "
    "ends_at_window, sun_clipped FROM flybys "
    "WHERE target_id = ?1 AND rise_gps >= ?2 - ?3 AND rise_gps <= ?4 AND set_gps >= ?2 ORDER BY rise_gps";

// The input files of a run.
inline constexpr const char* kInputsOfRun =
    "SELECT i.file_id, i.role, f.original_name, f.sha256, f.format FROM od_run_inputs i "
    "JOIN input_files f ON f.id = i.file_id WHERE i.run_id = ?1 ORDER BY i.file_id";

// The runs behind a schedule: its run and that run's ancestors (parent_run_id).
inline constexpr const char* kRunChainOfSchedule =
    "WITH RECURSIVE chain(run_id, depth) AS ("
    " SELECT run_id, 0 FROM schedules WHERE id = ?1"
    " UNION ALL SELECT r.parent_run_id, c.depth + 1 FROM chain c JOIN od_runs r ON r.id = c.run_id"
    " WHERE r.parent_run_id IS NOT NULL)"
    " SELECT run_id, depth FROM chain ORDER BY depth";

// The runs that used a file (the reverse of provenance: what to redo when a file is found wrong).
inline constexpr const char* kRunsUsingFile =
    "SELECT run_id, role FROM od_run_inputs WHERE file_id = ?1 ORDER BY run_id";

struct IndexedQuery {
  const char* name;
  const char* sql;
  const char* index;            // the index EXPLAIN QUERY PLAN must show
  bool ordered_by_index = true; // ORDER BY served by the index (no temporary sort)
};

// Every query above with the index it must use.
inline std::vector<IndexedQuery> indexedQueries() {
  return {
      {"observations of a satellite in a window", kObservationsOfSatelliteInWindow, "obs_epochs_by_satellite_time"},
      {"ephemerides valid in a window", kEphemeridesValidInWindow, "gps_ephemerides_by_validity"},
      {"precise orbit in a window", kPreciseOrbitInWindow, "precise_orbit_by_time"},
      {"precise clocks in a window", kPreciseClockInWindow, "precise_clock_by_time"},
      {"truth of a satellite in a window", kTruthOfSatelliteInWindow, "truth_states_by_satellite_time"},
      {"latest element set before t", kLatestElementSetBefore, "element_sets_by_object_epoch"},
      {"element set history in a window", kElementSetHistory, "element_sets_by_object_epoch"},
      {"element sets of an object, paged", kElementSetsOfObject, "element_sets_by_object_epoch", false},  // one object's sets, sorted
      {"states of a run in a window", kStatesOfRunInWindow, "od_states_by_run_time"},
      {"flybys of a target in a window", kFlybysOfTargetInWindow, "flybys_by_target_rise"},
      {"inputs of a run", kInputsOfRun, "PRIMARY KEY"},
      {"runs behind a schedule", kRunChainOfSchedule, "INTEGER PRIMARY KEY", false},  // a chain of a few rows
      {"runs using a file", kRunsUsingFile, "od_run_inputs_by_file"},
  };
}

}  // namespace ogns::storage::queries
