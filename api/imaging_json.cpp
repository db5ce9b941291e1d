#include "api/imaging_json.h"

#include <map>

namespace ogns::api {

namespace {

using Json = nlohmann::json;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

Json vec3Json(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json flightJson(const imaging::FlybyFlight& f, double tolerance_rad) {
  return Json{{"start", f.start.toIso8601(3)},
              {"within_tolerance_pct", 100.0 * f.within_fraction},
              {"tolerance_deg", tolerance_rad / kDeg},
              {"meets_95pct", f.within_fraction >= 0.95},
              {"max_error_deg", f.max_error_rad / kDeg},
              {"rms_error_deg", f.rms_error_rad / kDeg},
              {"error_at_image_start_deg", f.error_at_image_start_rad / kDeg},
              {"max_attitude_error_deg", f.max_attitude_error_rad / kDeg},
              {"max_wheel_speed_rpm", f.max_wheel_speed_radps * 60.0 / (2.0 * 3.14159265358979323846)},
              {"max_current_a", f.max_current_A},
              {"limited_samples", f.limited_samples},
              {"window_samples", f.window_samples}};
}

}  // namespace

Json imagingSlewJson(const imaging::SlewRecord& s, const imaging::ImagingPlan& plan, std::span<const Target> targets) {
  const imaging::SlewLimits& l = s.slew.limits();
  return Json{{"from", s.from_rest ? std::string("rest") : targets[plan.flybys[*s.from_flyby].target].name},
              {"start", s.start.toIso8601(3)},
              {"end", s.end.toIso8601(3)},
              {"angle_deg", s.slew.angle() / kDeg},
              {"duration_s", s.slew.duration()},
              {"axis_body", vec3Json(s.slew.axis())},
              {"peak_rate_deg_s", s.peakRate() / kDeg},
              {"peak_accel_deg_s2", s.peakAccel() / kDeg},
              {"max_rate_deg_s", l.max_rate_radps / kDeg},
              {"max_accel_deg_s2", l.max_accel_radps2 / kDeg},
              {"coast_s", s.slew.profile().coast_time_s}};
}

Json imagingPlanJson(const imaging::ImagingPlan& plan, std::span<const Target> targets, std::span<const std::int64_t> target_ids,
                     const imaging::FlythroughResult* fr, const imaging::FlythroughConfig* fc) {
  std::map<std::size_t, const imaging::FlybyFlight*> flights;
  if (fr) {
    for (const auto& f : fr->flights) flights[f.flyby] = &f;
  }
  const double tol = fc ? fc->tolerance_rad : imaging::FlythroughConfig{}.tolerance_rad;
  Json flybys = Json::array();
  for (std::size_t i = 0; i < plan.flybys.size(); ++i) {
    const auto& f = plan.flybys[i];
    const bool ok = f.status == imaging::ImagingStatus::kImageable;
    Json j{{"target", targets[f.target].name}};
    if (!target_ids.empty()) j["target_id"] = target_ids[f.target];
    j["status"] = imaging::imagingStatusName(f.status);
    j["imageable"] = ok;
    j["reason"] = f.reason.empty() ? Json(nullptr) : Json(f.reason);
    j["min_off_nadir_deg"] = f.min_off_nadir_rad / kDeg;
    j["slew"] = f.slew ? imagingSlewJson(*f.slew, plan, targets) : Json(nullptr);
    j["image_start"] = ok ? Json(f.image_start.toIso8601(3)) : Json(nullptr);
    j["image_end"] = ok ? Json(f.image_end.toIso8601(3)) : Json(nullptr);
    j["image_s"] = f.imageSeconds();
    if (f.has_window) j["off_nadir_window"] = {{"start", f.window_start.toIso8601(3)}, {"end", f.window_end.toIso8601(3)}};
    if (f.conflicting_flyby) j["conflicts_with"] = targets[plan.flybys[*f.conflicting_flyby].target].name;
    if (auto it = flights.find(i); it != flights.end()) j["flythrough"] = flightJson(*it->second, tol);
    flybys.push_back(std::move(j));
  }
  Json out{{"flybys", flybys},
           {"flyby_count", plan.flybys.size()},
           {"imageable", plan.imageable},
           {"image_s", plan.image_seconds},
           {"segments", plan.timeline.size()}};
  if (fr && fc) {
    std::size_t meeting = 0;
    for (const auto& f : fr->flights) meeting += f.within_fraction >= 0.95;
    out["flythrough"] = {{"model",
                          "3 reaction wheels (seed 000 Table 7 friction, current and speed limits), quaternion-error PD + "
                          "feed-forward, gravity-gradient/aerodynamic/SRP/residual-dipole torques, sensor and current noise"},
                         {"control_period_s", fc->control_period_s},
                         {"natural_frequency_radps", fc->gains.natural_frequency_radps},
                         {"damping", fc->gains.damping},
                         {"tolerance_deg", fc->tolerance_rad / kDeg},
                         {"flights", fr->flights.size()},
                         {"meeting_95pct", meeting},
                         {"worst_within_tolerance_pct", 100.0 * fr->worst_within_fraction},
                         {"worst_max_error_deg", fr->worst_max_error_rad / kDeg}};
  }
  return out;
}

}  // namespace ogns::api
