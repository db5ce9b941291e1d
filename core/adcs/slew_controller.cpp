#include "core/adcs/slew_controller.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "core/error.h"

namespace ogns::adcs {

namespace {

[[noreturn]] void bad(const char* field, const std::string& msg, const std::string& expected, double got) {
  throw Error(ErrorCode::kInvalidArgument, "slew: " + msg,
              {.field = field, .expected = expected, .got = std::to_string(got)});
}

// Appends n steps of Eq. 5.16 with acceleration a to the reference.
void propagate(SlewReference& ref, double dt, double a, long n) {
  for (long k = 0; k < n; ++k) {
    const double r = ref.r_rad.back(), rd = ref.rdot_radps.back();
    ref.t_s.push_back(ref.t_s.back() + dt);
    ref.r_rad.push_back(r + dt * rd + 0.5 * dt * dt * a);
    ref.rdot_radps.push_back(rd + dt * a);
    ref.rddot_radps2.push_back(a);
  }
}

}  // namespace

SlewReference slewTrajectoryEq516(const SlewTrajectoryOptions& o) {
  if (!(o.slew_angle_rad > 0.0)) bad("slew_angle_rad", "the slew angle must be > 0", "> 0", o.slew_angle_rad);
  if (!(o.accel_radps2 > 0.0)) bad("accel_radps2", "the slew acceleration must be > 0", "> 0", o.accel_radps2);
  if (!(o.dt_s > 0.0)) bad("dt_s", "the sample time must be > 0", "> 0", o.dt_s);
  if (o.lead_s < 0.0 || o.hold_s < 0.0 || o.tail_s < 0.0)
    bad("lead_s/hold_s/tail_s", "durations must be >= 0", ">= 0", std::min({o.lead_s, o.hold_s, o.tail_s}));
  const double T = 2.0 * std::sqrt(o.slew_angle_rad / o.accel_radps2);
  const long half = static_cast<long>(std::ceil(0.5 * T / o.dt_s - 1e-9));
  const double th = static_cast<double>(half) * o.dt_s;  // T/2 on the grid
  const double a = o.slew_angle_rad / (th * th);          // theta = a (T/2)^2 exactly
  SlewReference ref;
  ref.t_s = {0.0};
  ref.r_rad = {0.0};
  ref.rdot_radps = {0.0};
  ref.rddot_radps2 = {0.0};  // alpha = 0 at t = 0
  auto steps = [&](double d) { return static_cast<long>(std::llround(d / o.dt_s)); };
  propagate(ref, o.dt_s, 0.0, steps(o.lead_s));
  propagate(ref, o.dt_s, a, half);
  propagate(ref, o.dt_s, -a, half);
  ref.rdot_radps.back() = 0.0;  // exact on paper; remove the round-off
  propagate(ref, o.dt_s, 0.0, steps(o.hold_s));
  propagate(ref, o.dt_s, -a, half);
  propagate(ref, o.dt_s, a, half);
  ref.rdot_radps.back() = 0.0;
  propagate(ref, o.dt_s, 0.0, steps(o.tail_s));
  return ref;
}

SlewRunResult simulateSlewP(const SlewPlant& plant, const SlewReference& ref, const SlewRunOptions& opt) {
  if (ref.t_s.size() < 2 || ref.r_rad.size() != ref.t_s.size())
    bad("reference", "needs >= 2 samples with one angle each", ">= 2", static_cast<double>(ref.t_s.size()));
  if (!(plant.platform_inertia_kgm2 > 0.0))
    bad("platform_inertia_kgm2", "must be > 0", "> 0", plant.platform_inertia_kgm2);
  if (opt.substeps < 1) bad("substeps", "must be >= 1", ">= 1", opt.substeps);
  if (opt.std_window < 2) bad("std_window", "must be >= 2 samples", ">= 2", opt.std_window);
  if (opt.delay_samples < 0 || opt.delay_samples > 100) bad("delay_samples", "must be in 0..100", "0..100", opt.delay_samples);
  const ReactionWheel wheel(plant.wheel);
  const double Ip = plant.platform_inertia_kgm2, Jw = plant.wheel.inertia_kgm2;
  const double Kt = plant.wheel.torque_constant_NmpA;

  struct X { double th, thd, w; };
  // tau_w = K_tau i - f(w) (limits in appliedCurrent); I_p thdd = tau_w; J_w (wd - thdd) = tau_w.
  auto deriv = [&](const X& x, double i_cmd) {
    const double tau = Kt * wheel.appliedCurrent(i_cmd, x.w) - wheel.frictionTorque(x.w);
    const double thdd = tau / Ip;
    return X{x.thd, thdd, tau / Jw + thdd};
  };
  auto axpy = [](const X& x, double h, const X& d) { return X{x.th + h * d.th, x.thd + h * d.thd, x.w + h * d.w}; };

  SlewRunResult out;
  const std::size_t n = ref.t_s.size();
  out.t_s = ref.t_s;
  out.r_rad = ref.r_rad;
  out.theta_rad.resize(n);
  out.current_A.resize(n);
  out.wheel_radps.resize(n);
  X x{0.0, 0.0, 0.0};
  std::deque<double> win;
  double sum_err = 0.0, sum_signed = 0.0;
  std::deque<double> pending(static_cast<std::size_t>(opt.delay_samples), 0.0);  // commands not yet applied [A]
  for (std::size_t k = 0; k < n; ++k) {
    const double eps = ref.r_rad[k] - x.th;
    pending.push_back(opt.kp_A_per_rad * eps);
    const double ic = pending.front();  // held command; the limits act inside deriv with the current w
    pending.pop_front();
    const double i = wheel.appliedCurrent(ic, x.w);
    out.theta_rad[k] = x.th;
    out.current_A[k] = i;
    out.wheel_radps[k] = x.w;
    sum_err += std::abs(eps);
    sum_signed += eps;
    if (std::abs(eps) > out.max_error_rad) out.max_error_rad = std::abs(eps);
    if (std::abs(i) > out.max_abs_current_A) { out.max_abs_current_A = std::abs(i); out.max_current_signed_A = i; }
    if (std::abs(x.w) > out.max_abs_wheel_radps) { out.max_abs_wheel_radps = std::abs(x.w); out.max_wheel_signed_radps = x.w; }
    win.push_back(i);
    if (win.size() > static_cast<std::size_t>(opt.std_window)) win.pop_front();
    if (win.size() == static_cast<std::size_t>(opt.std_window)) {
      double m = 0.0;
      for (double v : win) m += v;
      m /= static_cast<double>(win.size());
      double s2 = 0.0;
      for (double v : win) s2 += (v - m) * (v - m);
      out.max_current_std_A = std::max(out.max_current_std_A, std::sqrt(s2 / static_cast<double>(win.size() - 1)));
    }
    if (k + 1 == n) break;
    const double h = (ref.t_s[k + 1] - ref.t_s[k]) / opt.substeps;
    for (int j = 0; j < opt.substeps; ++j) {
      const X k1 = deriv(x, ic), k2 = deriv(axpy(x, 0.5 * h, k1), ic), k3 = deriv(axpy(x, 0.5 * h, k2), ic),
              k4 = deriv(axpy(x, h, k3), ic);
      x.th += h / 6.0 * (k1.th + 2 * k2.th + 2 * k3.th + k4.th);
      x.thd += h / 6.0 * (k1.thd + 2 * k2.thd + 2 * k3.thd + k4.thd);
      x.w += h / 6.0 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
    }
  }
  out.mean_abs_error_rad = sum_err / static_cast<double>(n);
  out.mean_error_rad = sum_signed / static_cast<double>(n);
  {
    double m = 0.0, s2 = 0.0;
    std::size_t c = 0;
    const double t0 = out.t_s.back() - 2.0;
    for (std::size_t k = 0; k < n; ++k)
      if (out.t_s[k] >= t0) { m += out.current_A[k]; ++c; }
    m /= static_cast<double>(c);
    for (std::size_t k = 0; k < n; ++k)
      if (out.t_s[k] >= t0) s2 += (out.current_A[k] - m) * (out.current_A[k] - m);
    out.tail_current_std_A = c > 1 ? std::sqrt(s2 / static_cast<double>(c - 1)) : 0.0;
  }
  out.final_momentum_Nms = Ip * x.thd - Jw * (x.w - x.thd);
  return out;
}

}  // namespace ogns::adcs
