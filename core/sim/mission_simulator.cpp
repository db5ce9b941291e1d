#include "core/sim/mission_simulator.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/frames/teme.h"
#include "core/orbit/orbit_constants.h"
#include "core/sgp4/sgp4.h"

namespace ogns::sim {

const char* orbitSourceName(OrbitSource s) {
  switch (s) {
    case OrbitSource::kSunSynchronous: return "sun-synchronous";
    case OrbitSource::kElements: return "elements";
    case OrbitSource::kTle: return "tle";
  }
  return "?";
}

MissionSimulator::MissionSimulator(MissionScenario scenario) : sc_(std::move(scenario)) {
  auto bad = [](const char* field, const std::string& message, const std::string& expected, const std::string& got) {
    throw Error(ErrorCode::kInvalidArgument, message, {.field = field, .expected = expected, .got = got});
  };
  if (!(sc_.hours > 0.0) || sc_.hours > 24.0 * 31.0)
    bad("hours", "the simulated span must be positive and at most 31 days", "0 < hours <= 744", std::to_string(sc_.hours));
  if (!(sc_.receiver.interval_s > 0.0) || sc_.receiver.interval_s > sc_.hours * 3600.0)
    bad("interval", "the observation interval must be positive and within the span", "e.g. 1, 10 or 30 s",
        std::to_string(sc_.receiver.interval_s));
  if (!(sc_.truth.step_s > 0.0) || sc_.truth.step_s > 120.0)
    bad("truth_step", "the truth sample step must be in (0, 120] s (interpolation accuracy)", "e.g. 10 or 30 s",
        std::to_string(sc_.truth.step_s));
  if (!(sc_.spacecraft.mass_kg > 0.0) || sc_.spacecraft.drag_area_m2 < 0.0 || sc_.spacecraft.srp_area_m2 < 0.0)
    bad("spacecraft", "spacecraft mass must be positive and areas non-negative", "mass > 0 kg", sc_.spacecraft.name);
}

void MissionSimulator::run(const ObservationSimulator::Sink& sink, const Progress& progress) {
  if (ran_) throw Error(ErrorCode::kConflict, "MissionSimulator::run may be called once");
  ran_ = true;
  // No Earth orientation data: UT1 = UTC and no polar motion. The frames
  // are self-consistent (the same ArcFrame makes the truth's ITRF states and
  // every reader uses UT1 = UTC without EOP too).
  const EarthOrientation eop{};
  const orbit::ArcFrame frame(sc_.start, eop);
  const double span_s = sc_.hours * 3600.0;

  StateEci s0{};
  double tau0 = 0.0;
  switch (sc_.orbit) {
    case OrbitSource::kSunSynchronous:
      s0 = keplerToState(sunSynchronousElements(sc_.sso, sc_.start), orbit::kGmEgm96);
      break;
    case OrbitSource::kElements:
      s0 = keplerToState(sc_.elements, orbit::kGmEgm96);
      tau0 = frame.tau(sc_.elements_epoch);
      break;
    case OrbitSource::kTle: {
      const sgp4::Sgp4 sgp(sc_.tle);
      const sgp4::Sgp4Result r = sgp.propagate(0.0);
      if (r.error != 0) {
        throw Error(ErrorCode::kUnprocessable, std::string("SGP4 cannot use this TLE: ") + sgp4::sgp4ErrorMessage(r.error),
                    {.field = "tle", .expected = "an element set SGP4 propagates",
                     .got = std::to_string(sc_.tle.catalog_number)});
      }
      const Instant epoch = sc_.tle.epoch();
      const StateItrf itrf = temeToItrf(r.state, epoch, eop);
      tau0 = frame.tau(epoch);
      s0 = frame.toEci(tau0, itrf);
      break;
    }
  }
  if (std::abs(tau0) > 30.0 * 86400.0) {
    throw Error(ErrorCode::kInvalidArgument, "the orbit epoch is more than 30 days from the simulation start",
                {.field = "start", .expected = "a start within 30 days of the element epoch",
                 .got = frame.instant(tau0).toIso8601(0)});
  }

  const orbit::ForceModel model(truthForceModel(sc_.spacecraft), frame);
  const double step = sc_.truth.step_s;
  // One sample beyond each end: the receiver clock moves reception times
  // around the tags.
  truth_ = integrateTruthOrbit(model, s0, tau0, -step, span_s + step, sc_.truth,
                               [&](double f) { if (progress) progress("orbit", f); });
  initial_eci_ = truth_.eciAt(0.0);
  initial_elements_ = stateToKepler(initial_eci_, orbit::kGmEgm96);

  const Instant stop_t = stop();
  if (sc_.gps_records.empty()) {
    records_ = referenceConstellationRecords(sc_.start - Duration::hours(1.0), stop_t + Duration::hours(1.0), sc_.seed,
                                             sc_.constellation);
    store_ = BroadcastEphemerisStore{};
    store_.add(records_);
  } else {
    records_ = sc_.gps_records;
    store_ = BroadcastEphemerisStore{};
    store_.add(records_);
    store_.rejectInconsistent();
  }
  if (store_.size() == 0) {
    throw Error(ErrorCode::kUnprocessable, "no usable GPS navigation records",
                {.field = "nav", .expected = "GPS LNAV records (IODE = IODC mod 256, valid elements)"});
  }

  ObservationSimulator obs(truth_, store_, sc_.receiver, sc_.seed);
  types_ = obs.types();
  obs.run(sc_.start, stop_t, sink, [&](double f) { if (progress) progress("observations", f); });
  obs_stats_ = obs.stats();
  clock_ = obs.clock();
}

ClockSample MissionSimulator::receiverClockAt(const Instant& t) const {
  if (clock_.empty()) return {t, 0.0, 0.0};
  auto it = std::upper_bound(clock_.begin(), clock_.end(), t,
                             [](const Instant& x, const ClockSample& c) { return x < c.t_rx; });
  const ClockSample& c = it == clock_.begin() ? clock_.front() : *(it - 1);
  return {t, c.bias_s + c.drift_sps * (t - c.t_rx).toSeconds(), c.drift_sps};
}

NavHeader MissionSimulator::navHeader() const {
  NavHeader h;
  h.version = 3.04;
  h.file_type = 'N';
  h.system = 'G';
  h.gps_klobuchar = sc_.receiver.ionosphere.klobuchar;
  LeapSecondsInfo ls;
  ls.current_s = static_cast<int>(std::lround(sc_.start.taiMinusUtc() - kTaiMinusGps));
  ls.system = "GPS";
  h.leap_seconds = ls;
  return h;
}

}  // namespace ogns::sim
