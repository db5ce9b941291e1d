// MekfSequential (core/attitude/mekf.h): the one-sample-at-a-time filter for
// control loops gives the batch runMekf's estimates bit for bit (same code,
// same order of operations), with a given q0 and with the single-frame start.
#include <gtest/gtest.h>

#include "core/attitude/mekf.h"
#include "core/error.h"
#include "tests/core/attitude/attitude_scenario.h"

namespace ogns::attitude::test {
namespace {

void expectSame(const Scenario& sc, const MekfConfig& cfg) {
  const MekfResult batch = runMekf(sc.samples, sc.refs, cfg);
  MekfSequential seq(cfg);
  ASSERT_EQ(batch.estimates.size(), sc.samples.size());
  for (std::size_t k = 0; k < sc.samples.size(); ++k) {
    const AttitudeEstimate& a = seq.step(sc.samples[k], sc.refs[k]);
    const AttitudeEstimate& b = batch.estimates[k];
    ASSERT_EQ(a.valid, b.valid) << k;
    EXPECT_EQ(a.q_BN.coeffs(), b.q_BN.coeffs()) << k;
    EXPECT_EQ(a.bias_B, b.bias_B) << k;
    EXPECT_EQ(a.P_att, b.P_att) << k;
  }
  EXPECT_EQ(seq.totals().mag_used, batch.totals.mag_used);
  EXPECT_EQ(seq.totals().css_used, batch.totals.css_used);
}

TEST(AttitudeMekfSequential, SameAsBatchWithGivenStart) {
  ScenarioOptions o;
  o.duration_s = 1200.0;
  const Scenario sc = makeScenario(o);
  MekfConfig cfg = MekfConfig::fromSensorModels(o.css, o.mag, o.gyro);
  cfg.q0_BN = applyError(sc.q_true[0], 0.3 * Eigen::Vector3d(1.0, -2.0, 0.5).normalized());
  expectSame(sc, cfg);
}

TEST(AttitudeMekfSequential, SameAsBatchWithSingleFrameStart) {
  ScenarioOptions o;
  o.duration_s = 1200.0;
  const Scenario sc = makeScenario(o);
  expectSame(sc, MekfConfig::fromSensorModels(o.css, o.mag, o.gyro));
}

TEST(AttitudeMekfSequential, RejectsOutOfOrderSamplesAndScaleStates) {
  ScenarioOptions o;
  o.duration_s = 60.0;
  const Scenario sc = makeScenario(o);
  MekfSequential seq(MekfConfig::fromSensorModels(o.css, o.mag, o.gyro));
  seq.step(sc.samples[1], sc.refs[1]);
  EXPECT_THROW(seq.step(sc.samples[0], sc.refs[0]), Error);
  MekfConfig c = MekfConfig::fromSensorModels(o.css, o.mag, o.gyro);
  c.estimate_css_scale = true;
  EXPECT_THROW(MekfSequential{c}, Error);
}

}  // namespace
}  // namespace ogns::attitude::test
