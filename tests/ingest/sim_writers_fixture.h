#pragma once
// A short simulated scenario (core/sim defaults: 2U CubeSat, 500 km SSO,
// reference constellation, dual frequency) shared by the writer round-trip
// tests: the epochs, the GPS records and the truth, computed once.

#include <vector>

#include "core/sim/mission_simulator.h"

namespace ogns::test {

struct SimulatedDay {
  sim::MissionScenario scenario;
  std::vector<ObservationEpoch> epochs;
  std::vector<sim::EpochTruth> truth;
  std::unique_ptr<sim::MissionSimulator> simulator;
};

// 20 minutes, dual frequency, seed 3 (built on the first call).
inline const SimulatedDay& shortSimulation() {
  static const SimulatedDay day = [] {
    SimulatedDay d;
    d.scenario.hours = 20.0 / 60.0;
    d.scenario.seed = 3;
    d.scenario.receiver.dual_frequency = true;
    d.simulator = std::make_unique<sim::MissionSimulator>(d.scenario);
    d.simulator->run([&](const ObservationEpoch& e, const sim::EpochTruth& t) {
      d.epochs.push_back(e);
      d.truth.push_back(t);
    });
    return d;
  }();
  return day;
}

}  // namespace ogns::test
