#include "core/gnss/sps_measurement.h"

namespace ogns {

SpsMeasurementExtractor::SpsMeasurementExtractor(const ObservationHeader& header) {
  const ObsTypeList* t = header.typesFor(GnssSystem::kGps);
  if (!t) return;
  c1_ = t->find(Signal::kL1Ca, 'C');
  p1_ = t->find(Signal::kL1P, 'C');
  p2_ = t->find(Signal::kL2P, 'C');
  l2_ = t->find(Signal::kL2P, 'L');
  const int l1p = t->find(Signal::kL1P, 'L');
  const int l1c = t->find(Signal::kL1Ca, 'L');
  l1_ = (l1p >= 0 && l2_ >= 0) ? l1p : (l1c >= 0 ? l1c : l1p);
  d1_ = t->find(Signal::kL1Ca, 'D');
  if (d1_ < 0) d1_ = t->find(Signal::kL1P, 'D');
  s1_ = t->find(Signal::kL1Ca, 'S');
  if (s1_ < 0) s1_ = t->find(Signal::kL1P, 'S');
  avail_ = {c1_ >= 0, p1_ >= 0, p2_ >= 0, l1_ >= 0, l2_ >= 0, d1_ >= 0, s1_ >= 0};
}

void SpsMeasurementExtractor::extract(const ObservationEpoch& epoch, SpsEpoch& out) const {
  out.t_tag = epoch.t;
  out.flag = epoch.flag;
  out.sats.clear();
  out.skipped_other_systems = 0;
  if (!epoch.hasObservations()) return;
  auto value = [&](std::size_t i, int slot) {
    return slot >= 0 ? epoch.at(i, slot).value : SpsSatelliteObs::kNaN;
  };
  for (std::size_t i = 0; i < epoch.size(); ++i) {
    if (epoch.satellites[i].system != GnssSystem::kGps) {
      ++out.skipped_other_systems;
      continue;
    }
    SpsSatelliteObs o;
    o.sat = epoch.satellites[i];
    o.c1_m = value(i, c1_);
    o.p1_m = value(i, p1_);
    o.p2_m = value(i, p2_);
    o.l1_cyc = value(i, l1_);
    o.l2_cyc = value(i, l2_);
    o.d1_hz = value(i, d1_);
    o.s1 = value(i, s1_);
    if (l1_ >= 0) o.lli1 = epoch.at(i, l1_).lli;
    if (l2_ >= 0) o.lli2 = epoch.at(i, l2_).lli;
    out.sats.push_back(o);
  }
}

}  // namespace ogns
