#pragma once
// `ogns simulate` without the files: a whole mission scenario from a
// description to the truth orbit, the GPS navigation records and the
// receiver's observations (the CLI writes them as SP3, RINEX 3 navigation
// and RINEX 3 observation files with the ingest/ writers).
//
//   MissionScenario sc;                       // defaults: 2U CubeSat, 500 km SSO, LTAN 10:30
//   MissionSimulator sim(sc);
//   sim.run([&](const ObservationEpoch& e, const EpochTruth& t) { ... });
//   sim.truth().stateAt(t);  sim.gpsRecords();  sim.observationStats();
//
// Steps: (1) the initial state (Sun-synchronous design, Keplerian elements
// or SGP4 from a TLE at its epoch, TEME -> ITRF -> Eci) integrated over the
// span (truth_orbit.h); (2) GPS records: the caller's (a real navigation
// file) or the 24-slot reference constellation (gps_reference_constellation.h)
// in a BroadcastEphemerisStore; (3) observations (observation_simulator.h).
// Everything random comes from `seed`: the same scenario and seed give the
// same numbers, bit for bit.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/nav_header.h"
#include "core/sgp4/mean_elements.h"
#include "core/sim/gps_reference_constellation.h"
#include "core/sim/observation_simulator.h"
#include "core/sim/orbit_design.h"
#include "core/sim/truth_orbit.h"

namespace ogns::sim {

enum class OrbitSource : std::uint8_t {
  kSunSynchronous,  // MissionScenario::sso at `start`
  kElements,        // MissionScenario::elements at elements_epoch
  kTle,             // MissionScenario::tle (SGP4 state at the TLE epoch)
};
const char* orbitSourceName(OrbitSource s);  // "sun-synchronous", "elements", "tle"

struct MissionScenario {
  std::string satellite_name = "OGNS-SIM 2U";
  // First receiver epoch (receiver time) and truth start; default
  // 2025-03-20T00:00:00 GPS time.
  Instant start = Instant::fromCalendar({2025, 3, 20, 0, 0, 0.0}, TimeScale::kGps);
  double hours = 24.0;                            // span [h]
  OrbitSource orbit = OrbitSource::kSunSynchronous;
  SunSynchronousOrbit sso;
  KeplerElements elements;       // kElements
  Instant elements_epoch;        // kElements
  sgp4::MeanElements tle;        // kTle
  SpacecraftModel spacecraft = cubeSat2U();
  TruthOrbitOptions truth;       // sample step, integrator tolerances
  ReceiverModel receiver;
  // Real broadcast records (e.g. a RINEX navigation file); empty = the
  // reference constellation. With real records the Klobuchar coefficients
  // of their header should be put in receiver.ionosphere.klobuchar.
  std::vector<GpsEphemeris> gps_records;
  ReferenceConstellationOptions constellation;
  std::uint64_t seed = 1;
};

class MissionSimulator {
 public:
  // Checks the scenario (Error(kInvalidArgument) naming the field).
  explicit MissionSimulator(MissionScenario scenario);

  // Progress: stage ("orbit", "observations") and fraction done.
  using Progress = std::function<void(const char* stage, double fraction)>;
  // Integrates the truth, builds the navigation data and simulates the
  // observations, calling `sink` for each epoch. Call once.
  void run(const ObservationSimulator::Sink& sink, const Progress& progress = {});

  const MissionScenario& scenario() const { return sc_; }
  Instant stop() const { return sc_.start + Duration::hours(sc_.hours); }
  // Available after run():
  const TruthOrbit& truth() const { return truth_; }
  const orbit::ArcFrame& frame() const { return truth_.frame(); }
  const StateEci& initialState() const { return initial_eci_; }   // at start
  const KeplerElements& initialElements() const { return initial_elements_; }  // osculating, at start
  const std::vector<GpsEphemeris>& gpsRecords() const { return records_; }
  bool referenceConstellation() const { return sc_.gps_records.empty(); }
  const BroadcastEphemerisStore& gpsStore() const { return store_; }
  const ObsTypeList& observationTypes() const { return types_; }
  const ObservationSimStats& observationStats() const { return obs_stats_; }
  const std::vector<ClockSample>& receiverClock() const { return clock_; }
  // The receiver clock offset at GPS time t [s] and its rate (the last
  // sample at or before t extrapolated with its drift).
  ClockSample receiverClockAt(const Instant& t) const;
  // Navigation header for the written file: Klobuchar coefficients of the
  // ionosphere model, leap seconds at the start.
  NavHeader navHeader() const;

 private:
  MissionScenario sc_;
  TruthOrbit truth_;
  StateEci initial_eci_{};
  KeplerElements initial_elements_{};
  std::vector<GpsEphemeris> records_;
  BroadcastEphemerisStore store_;
  ObsTypeList types_;
  ObservationSimStats obs_stats_;
  std::vector<ClockSample> clock_;
  bool ran_ = false;
};

}  // namespace ogns::sim
