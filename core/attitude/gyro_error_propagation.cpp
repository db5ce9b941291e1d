#include "core/attitude/gyro_error_propagation.h"

#include <cmath>

#include "core/attitude/quaternion.h"

namespace ogns::attitude {

ErrorStepMatrices errorStepMatrices(const Eigen::Vector3d& omega_hat_B, double dt_s, double sigma_v,
                                    double sigma_u, double sign) {
  const double w = omega_hat_B.norm();
  const double x = w * dt_s;
  const double dt = dt_s;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  // Coefficients of [w x] and [w x]^2 (M&C Eqs. 6.84-6.85 and 6.83). Below
  // x = 0.1 rad the closed forms cancel catastrophically (c5's numerator is
  // x^5/60 made of O(x) terms), so their Taylor series are used; the first
  // dropped term is below 1e-11 relative there.
  double c1, c2, c3, c4, c5;
  if (x < 0.1) {
    const double x2 = x * x, x4 = x2 * x2;
    c1 = dt * (1.0 - x2 / 6.0 + x4 / 120.0);                    // sin x / w
    c2 = dt2 * (0.5 - x2 / 24.0 + x4 / 720.0);                  // (1 - cos x) / w^2
    c3 = dt3 * (1.0 / 6.0 - x2 / 120.0 + x4 / 5040.0);          // (x - sin x) / w^3
    c4 = dt4 * (1.0 / 24.0 - x2 / 720.0 + x4 / 40320.0);        // (x^2/2 + cos x - 1) / w^4
    c5 = dt5 * (1.0 / 60.0 - x2 / 2520.0 + x4 / 181440.0);      // (x^3/3 + 2 sin x - 2x) / w^5
  } else {
    const double s = std::sin(x), c = std::cos(x);
    const double w2 = w * w, w3 = w2 * w;
    c1 = s / w;
    c2 = (1.0 - c) / w2;
    c3 = (x - s) / w3;
    c4 = (0.5 * x * x + c - 1.0) / (w2 * w2);
    c5 = (x * x * x / 3.0 + 2.0 * s - 2.0 * x) / (w3 * w2);
  }
  // Every block is a I + b [w x] + c [w x]^2, with [w x]^2 = w w^T - |w|^2 I:
  // filled entry by entry (no 3 x 3 products).
  const Eigen::Vector3d& w3 = omega_hat_B;
  const double wx = w3.x(), wy = w3.y(), wz = w3.z();
  const double w2 = wx * wx + wy * wy + wz * wz;
  auto block = [&](double a, double b, double c, auto&& out) {
    const double d = a - c * w2;
    out(0, 0) = d + c * wx * wx;
    out(1, 1) = d + c * wy * wy;
    out(2, 2) = d + c * wz * wz;
    const double xy = c * wx * wy, xz = c * wx * wz, yz = c * wy * wz;
    out(0, 1) = xy - b * wz;
    out(1, 0) = xy + b * wz;
    out(0, 2) = xz + b * wy;
    out(2, 0) = xz - b * wy;
    out(1, 2) = yz - b * wx;
    out(2, 1) = yz + b * wx;
  };

  ErrorStepMatrices m;
  // Phi11 = exp(-[w x] dt); Phi12 = sign * int_0^dt exp(-[w x] s) ds.
  block(1.0, -c1, c2, m.Phi.topLeftCorner<3, 3>());
  block(sign * dt, -sign * c2, sign * c3, m.Phi.topRightCorner<3, 3>());
  const double qv = sigma_v * sigma_v, qu = sigma_u * sigma_u;
  block(qv * dt + qu * dt3 / 3.0, 0.0, qu * c5, m.Q.topLeftCorner<3, 3>());
  block(sign * qu * 0.5 * dt2, -sign * qu * c3, sign * qu * c4, m.Q.topRightCorner<3, 3>());
  m.Q.bottomLeftCorner<3, 3>() = m.Q.topRightCorner<3, 3>().transpose();
  m.Q.bottomRightCorner<3, 3>() = qu * dt * Eigen::Matrix3d::Identity();
  return m;
}

}  // namespace ogns::attitude
