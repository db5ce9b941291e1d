#include "core/orbit/filter_dynamics.h"

#include <cmath>

#include "core/orbit/zonal_gravity.h"

namespace ogns::orbit {

Eigen::Matrix3d rtnAxes(const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  Eigen::Matrix3d e;
  const Eigen::Vector3d rh = r.normalized();
  const Eigen::Vector3d nh = r.cross(v).normalized();
  e.col(0) = rh;
  e.col(1) = nh.cross(rh);
  e.col(2) = nh;
  return e;
}

namespace {

using Vector66d = Eigen::Matrix<double, 66, 1>;

// The three model back-ends behind one small interface: the acceleration,
// and the acceleration with da/dr, da/dv, da/dB.
struct LeoTwoBody {
  TwoBody g;
  Eigen::Vector3d acc(double, const Eigen::Vector3d& r, const Eigen::Vector3d&) const { return g.acceleration(r); }
  Eigen::Vector3d acc(double, const Eigen::Vector3d& r, const Eigen::Vector3d&, AccelerationPartials& p) const {
    p.da_dv.setZero();
    p.da_db.setZero();
    return g.acceleration(r, p.da_dr);
  }
};
struct LeoTwoBodyJ2 {
  TwoBodyJ2 g;
  Eigen::Vector3d acc(double, const Eigen::Vector3d& r, const Eigen::Vector3d&) const { return g.acceleration(r); }
  Eigen::Vector3d acc(double, const Eigen::Vector3d& r, const Eigen::Vector3d&, AccelerationPartials& p) const {
    p.da_dv.setZero();
    p.da_db.setZero();
    return g.acceleration(r, p.da_dr);
  }
};
struct Full {
  const ForceModel& m;
  Eigen::Vector3d acc(double tau, const Eigen::Vector3d& r, const Eigen::Vector3d& v) const {
    return m.acceleration(tau, r, v);
  }
  Eigen::Vector3d acc(double tau, const Eigen::Vector3d& r, const Eigen::Vector3d& v, AccelerationPartials& p) const {
    return m.acceleration(tau, r, v, p);
  }
};

// Empirical acceleration E(r, v) a_emp(tau) [m/s^2].
struct Empirical {
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  double tau0 = 0.0;
  double inv_tau = 0.0;
  bool active = false;
  double decay(double tau) const { return std::exp(-(tau - tau0) * inv_tau); }
  Eigen::Vector3d at(double tau, const Eigen::Vector3d& r, const Eigen::Vector3d& v) const {
    if (!active) return Eigen::Vector3d::Zero();
    return rtnAxes(r, v) * (a0 * decay(tau));
  }
};

template <class M>
Vector6d derivative(const M& m, const Empirical& emp, double tau, const Vector6d& y) {
  Vector6d dy;
  const Eigen::Vector3d r = y.head<3>(), v = y.tail<3>();
  dy.head<3>() = v;
  dy.tail<3>() = m.acc(tau, r, v) + emp.at(tau, r, v);
  return dy;
}

// G = [0; da/dB, E decay] (6x4).
inline Eigen::Matrix<double, 3, 4> parameterPartials(const AccelerationPartials& p, const Empirical& emp, double tau,
                                                     const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 3, 4> g = Eigen::Matrix<double, 3, 4>::Zero();
  g.col(0) = p.da_db;
  if (emp.active) g.rightCols<3>() = rtnAxes(r, v) * emp.decay(tau);
  return g;
}

template <class M>
FilterStepOutput taylorStep(const M& m, const Empirical& emp, double tau, const Vector6d& y, double h, bool psi) {
  FilterStepOutput out;
  AccelerationPartials p;
  const Eigen::Vector3d r = y.head<3>(), v = y.tail<3>();
  Vector6d k1;
  k1.head<3>() = v;
  k1.tail<3>() = m.acc(tau, r, v, p) + emp.at(tau, r, v);
  const Vector6d k2 = derivative(m, emp, tau + 0.5 * h, Vector6d(y + (0.5 * h) * k1));
  const Vector6d k3 = derivative(m, emp, tau + 0.5 * h, Vector6d(y + (0.5 * h) * k2));
  const Vector6d k4 = derivative(m, emp, tau + h, Vector6d(y + h * k3));
  out.y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  out.phi = taylorStm(p.da_dr, p.da_dv, h);  // thesis Eq. 3.10
  if (psi) {
    // Psi ~ G h + (F G + G D) h^2 / 2 with G = [0; Gv]: Psi_r = Gv h^2/2,
    // Psi_v = Gv h + (Bv Gv + Gv D) h^2/2.
    const Eigen::Matrix<double, 3, 4> gv = parameterPartials(p, emp, tau, r, v);
    Eigen::Matrix<double, 3, 4> gvd = gv;
    gvd.col(0).setZero();
    gvd.rightCols<3>() *= -emp.inv_tau;
    const double h2 = 0.5 * h * h;
    out.psi.topRows<3>() = h2 * gv;
    out.psi.bottomRows<3>() = h * gv + h2 * (p.da_dv * gv + gvd);
  }
  return out;
}

template <class M>
Vector66d variationalDerivative66(const M& m, const Empirical& emp, double tau, const Vector66d& z) {
  AccelerationPartials p;
  const Eigen::Vector3d r = z.head<3>(), v = z.segment<3>(3);
  Vector66d dz;
  dz.head<3>() = v;
  dz.segment<3>(3) = m.acc(tau, r, v, p) + emp.at(tau, r, v);
  const Eigen::Map<const Matrix6d> phi(z.data() + 6);
  Eigen::Map<Matrix6d> dphi(dz.data() + 6);
  dphi.topRows<3>() = phi.bottomRows<3>();
  dphi.bottomRows<3>() = p.da_dr * phi.topRows<3>() + p.da_dv * phi.bottomRows<3>();
  const Eigen::Map<const Matrix64d> psi(z.data() + 42);
  Eigen::Map<Matrix64d> dpsi(dz.data() + 42);
  dpsi.topRows<3>() = psi.bottomRows<3>();
  dpsi.bottomRows<3>() =
      p.da_dr * psi.topRows<3>() + p.da_dv * psi.bottomRows<3>() + parameterPartials(p, emp, tau, r, v);
  return dz;
}

template <class M>
FilterStepOutput variationalStep(const M& m, const Empirical& emp, double tau, const Vector6d& y, double h) {
  Vector66d z = Vector66d::Zero();
  z.head<6>() = y;
  Eigen::Map<Matrix6d>(z.data() + 6).setIdentity();
  z = rk4Step([&](double t, const Vector66d& s) { return variationalDerivative66(m, emp, t, s); }, tau, z, h);
  FilterStepOutput out;
  out.y = z.head<6>();
  out.phi = Eigen::Map<const Matrix6d>(z.data() + 6);
  out.psi = Eigen::Map<const Matrix64d>(z.data() + 42);
  return out;
}

template <class M>
FilterStepOutput stepWith(const M& m, const Empirical& emp, double tau, const Vector6d& y, double h,
                          StmMethod method, bool psi) {
  if (method == StmMethod::kTaylor2) return taylorStep(m, emp, tau, y, h, psi);
  return variationalStep(m, emp, tau, y, h);
}

}  // namespace

FilterDynamics::FilterDynamics(const ForceModelConfig& config, const ArcFrame& frame)
    : config_(config), frame_(frame) {
  const bool closed_form = (config.gravity == GravityModelKind::kTwoBody || config.gravity == GravityModelKind::kJ2) &&
                           config.field == GravityField::kEgm96 && !config.drag && !config.sun && !config.moon &&
                           !config.srp;
  if (!closed_form) model_.emplace(config, frame);
}

FilterStepOutput FilterDynamics::step(double tau0, const Vector6d& y_eci, double h, StmMethod method,
                                      const FilterStepInput& in) const {
  Empirical emp;
  if (in.emp_tau_s > 0.0) {
    emp.active = true;
    emp.a0 = in.a_emp_rtn_mps2;
    emp.tau0 = tau0;
    emp.inv_tau = 1.0 / in.emp_tau_s;
  }
  if (model_) {
    if (config_.drag) model_->setDragParameter(in.drag_b_m2pkg);
    return stepWith(Full{*model_}, emp, tau0, y_eci, h, method, in.want_sensitivities);
  }
  if (config_.gravity == GravityModelKind::kTwoBody) {
    return stepWith(LeoTwoBody{}, emp, tau0, y_eci, h, method, in.want_sensitivities);
  }
  return stepWith(LeoTwoBodyJ2{}, emp, tau0, y_eci, h, method, in.want_sensitivities);
}

}  // namespace ogns::orbit
