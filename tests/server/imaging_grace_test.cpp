// Issue 16 "done when": on the GRACE-A day (shared/data/grace-a-2007-080,
// 2007-03-21) with tests/data/targets/cities23.csv at a 30 deg mask, the
// imaging plan over the RDEKF orbit (the whole day at 1 s, iono-free
// pseudoranges every epoch, started from SPS + carrier-phase velocity like
// `ogns rdekf --ic sps-tdcp`; cubic interpolation as sampled_ephemeris.h
// advises for 1 s OD output) lists for every flyby: imageable or not and
// why, slew time, peak rate and acceleration, achieved image duration; every
// planned slew within its limits and every imageable flyby's boresight on
// its target at the profile level (tests/core/imaging/plan_checks.h).
// Platform: seed 000's test platform (Sec. 5.2.7, 5.3.2: I = 2.605e-2 kg m^2
// about every axis, L_RW = 1.906e-3 N m s, tau = 1.157e-3 N m: 4.19 deg/s,
// 2.54 deg/s^2), boresight +z, +x toward the velocity, off-nadir limit 45 deg,
// 60 s images centred on the culmination, 5 s settle.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "core/flyby/exact_predictor.h"
#include "core/flyby/sampled_ephemeris.h"
#include "core/imaging/imaging_planner.h"
#include "core/imaging/plan_flythrough.h"
#include "core/orbit/initial_conditions.h"
#include "core/orbit/rdekf_run.h"
#include "core/orbit/rdekf_sps.h"
#include "server/cmd_rdekf_inputs.h"
#include "tests/core/flyby/grace_truth.h"
#include "tests/core/imaging/plan_checks.h"
#include "tests/support/test_data.h"

namespace ogns::server {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The RDEKF product, cities23 and the 30 deg plan, built once for the tests
// of this file (the RDEKF day is the slow part).
struct GracePlan {
  std::unique_ptr<SampledEphemeris> product;
  std::vector<Target> targets;
  std::vector<Pass> passes;
  std::unique_ptr<imaging::PointingGeometry> geo;
  imaging::ImagingPlan plan;
};

const GracePlan& gracePlan() {
  static const std::unique_ptr<GracePlan> cached = [] {
    auto gp = std::make_unique<GracePlan>();
    const std::string dir = test::sharedData("grace-a-2007-080/");
    const auto eph = rdekf::loadEphemeris({{dir + "brdc0800.07n.gz"}, {}, {}});
    const rdekf::Observations obs =
        rdekf::loadObservations(dir + "graa0800.07o.gz", *eph, orbit::PseudorangeObservable::kIonoFreeP1P2);
    rdekf::FilterFlags f;  // the model defaults of `ogns rdekf`
    orbit::RdekfMeasurementSetup setup;  // the recommended set-up on this file (P1/P2, GRACE A antenna, smoothing)
    setup.observable = orbit::PseudorangeObservable::kIonoFreeP1P2;
    setup.antenna_up_m = 0.45;
    setup.carrier_smoothing_s = 300.0;
    setup.sigma_pseudorange_m = orbit::defaultPseudorangeSigma(setup.observable);
    const orbit::RdekfConfig config = rdekf::buildConfig(f, setup);
    const Instant start = obs.epochs.front().t;
    const orbit::ArcFrame frame(start, EarthOrientation{});
    orbit::SpsFixOptions so;
    so.antenna_up_m = config.antenna_up_m;
    const orbit::InitialCondition ic = orbit::spsInitialCondition(obs.sps_epochs, 0, obs.sps_availability, *eph, so,
                                                                  orbit::InitialConditionKind::kSpsCarrierPhase);
    orbit::RdekfRunOptions o;
    o.start = ic.t;
    o.stop = obs.epochs.back().t;
    o.carrier_smoothing = setup.carrierSmoothing();
    const orbit::RdekfRunResult r =
        orbit::runRdekf(config, frame, obs.epochs, orbit::MeasurementSchedule::everyEpoch(), ic, o);
    std::vector<TimedStateItrf> states;
    for (const auto& s : r.states) states.push_back({s.t, s.s, true});
    OrbitInterpolationOptions io;
    io.order = 3;
    gp->product = std::make_unique<SampledEphemeris>(std::move(states), "RDEKF GRACE-A 2007-03-21", io, 1.0);

    gp->targets = test::loadCities23(30 * kDeg);
    const Instant t0 = gp->product->begin() + Duration::seconds(1), t1 = gp->product->end() - Duration::seconds(1);
    gp->passes = findPassesExact(*gp->product, gp->targets, t0, t1);
    imaging::ImagingConfig c;
    c.agility.inertia_kgm2 = 2.605e-2 * Eigen::Matrix3d::Identity();
    c.agility.wheel_momentum_nms = 1.906e-3;
    c.agility.wheel_torque_nm = 1.157e-3;
    c.max_off_nadir_rad = 45 * kDeg;
    c.image_duration_s = 60.0;
    c.settle_s = 5.0;
    gp->geo = std::make_unique<imaging::PointingGeometry>(*gp->product, EarthOrientation{}, c.pointing);
    gp->plan = imaging::planImaging(*gp->geo, gp->passes, gp->targets, t0, t1, c);
    return gp;
  }();
  return *cached;
}

TEST(ImagingGraceARef, ThirtyDegreePlanOverTheRdekfOrbit) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz");
  const GracePlan& gp = gracePlan();
  const auto& passes = gp.passes;
  const auto& targets = gp.targets;
  const auto& geo = *gp.geo;
  const auto& plan = gp.plan;
  ASSERT_EQ(passes.size(), 31u);  // bench/RESULTS.md issue 5: 31 passes at 30 deg on this day
  ASSERT_EQ(plan.flybys.size(), passes.size());
  double worst = 0.0;
  test::checkImagingPlan(geo, plan, passes, targets, &worst);

  std::printf("%-16s %-20s %8s %7s %9s %10s %8s  %s\n", "target", "status", "slew_s", "slew_deg", "peak_dps",
              "peak_dps2", "image_s", "reason");
  std::size_t by_status[5] = {};
  for (const auto& fl : plan.flybys) {
    ++by_status[static_cast<int>(fl.status)];
    const bool s = fl.slew.has_value();
    std::printf("%-16s %-20s %8.1f %7.1f %9.3f %10.3f %8.1f  %s\n", targets[fl.target].name.c_str(),
                imaging::imagingStatusName(fl.status), s ? fl.slew->slew.duration() : 0.0,
                s ? fl.slew->slew.angle() / kDeg : 0.0, s ? fl.slew->peakRate() / kDeg : 0.0,
                s ? fl.slew->peakAccel() / kDeg : 0.0, fl.imageSeconds(), fl.reason.c_str());
    if (fl.status == imaging::ImagingStatus::kImageable) {
      // Eq. 5.17-5.18 as the seed prints them (two decimals: +0.005)
      EXPECT_LE(fl.slew->peakRate(), (4.19 + 0.005) * kDeg);
      EXPECT_LE(fl.slew->peakAccel(), (2.54 + 0.005) * kDeg);
    }
  }
  std::printf("GRACE-A 30 deg: %zu flybys, %zu imageable (%.0f s), off-nadir %zu, too short %zu, slew %zu, overlap %zu; "
              "worst profile pointing error %.2e rad\n",
              plan.flybys.size(), plan.imageable, plan.image_seconds, by_status[1], by_status[2], by_status[3],
              by_status[4], worst);
  EXPECT_GT(plan.imageable, 10u);
}

}  // namespace
}  // namespace ogns::server

namespace ogns::server {
namespace {

// Issue 16 "done when": the planned profile flown through the reaction-wheel
// dynamics and the tracking controller (core/imaging/plan_flythrough.h:
// three LORIS wheels with the seed 000 Table 7 friction and its current /
// speed limits, gravity gradient + aerodynamic + SRP + residual-dipole
// torques, star tracker 10", gyro 1e-5 rad/s, tachometer 0.1 rad/s and
// 1 mA current noise, 10 Hz control, wn = 1 rad/s, zeta = 0.9, integral
// pole 0.3 rad/s): the boresight within 0.5 deg of the target for >= 95 %
// of every image window. Also with the friction feed-forward 20 % off (a
// friction-model error of ~3e-4 N m the loop must absorb: 0.6 deg steady
// with PD only) the bound holds.
TEST(ImagingGraceARef, FlownThroughTheWheelDynamicsStaysWithinHalfADegree) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  OGNS_REQUIRE_SHARED("grace-a-2007-080/brdc0800.07n.gz");
  const GracePlan& gp = gracePlan();
  ASSERT_GT(gp.plan.imageable, 10u);
  for (double friction : {1.0, 0.8}) {
    imaging::FlythroughConfig fc;
    fc.friction_compensation = friction;
    const imaging::FlythroughResult fr = imaging::flyImagingPlan(*gp.geo, gp.plan, gp.targets, fc);
    ASSERT_EQ(fr.flights.size(), gp.plan.imageable);
    std::printf("friction feed-forward x%.1f\n%-16s %8s %8s %9s %9s %9s %10s %9s %8s\n", friction, "target", "window_s",
                "within%", "max_deg", "rms_deg", "start_deg", "maxatt_deg", "max_w_rps", "max_i_A");
    for (const auto& fl : fr.flights) {
      const auto& f = gp.plan.flybys[fl.flyby];
      std::printf("%-16s %8.1f %8.2f %9.4f %9.4f %9.4f %10.3f %9.1f %8.3f\n", gp.targets[f.target].name.c_str(),
                  (fl.image_end - fl.image_start).toSeconds(), 100.0 * fl.within_fraction, fl.max_error_rad / kDeg,
                  fl.rms_error_rad / kDeg, fl.error_at_image_start_rad / kDeg, fl.max_attitude_error_rad / kDeg,
                  fl.max_wheel_speed_radps, fl.max_current_A);
      EXPECT_GE(fl.within_fraction, 0.95) << gp.targets[f.target].name;
      EXPECT_GT(fl.window_samples, 100u);
    }
    std::printf("worst within 0.5 deg: %.2f %%, worst max error %.4f deg, %zu control steps\n",
                100.0 * fr.worst_within_fraction, fr.worst_max_error_rad / kDeg, fr.steps);
  }
}

}  // namespace
}  // namespace ogns::server
