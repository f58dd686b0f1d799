#include "dgpos/photo/camera.hpp"

#include <algorithm>
#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"

namespace dgpos::photo {

bool Camera::Validate(std::string* why) const {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!(focal_length_m > 0.0) || !std::isfinite(focal_length_m)) return fail("focal_length_mm must be > 0");
  if (!(format_m.x() > 0.0) || !(format_m.y() > 0.0) || !format_m.allFinite())
    return fail("format_mm must be two values > 0");
  if (!(pixel_size_m > 0.0)) return fail("pixel_size_um must be > 0");
  if (!principal_point_m.allFinite() || !l_bc_b.allFinite()) return fail("principal_point/lever_arm must be finite");
  const double lim = 10.0 * kDeg;
  if (!(std::abs(boresight.omega) < lim && std::abs(boresight.phi) < lim && std::abs(boresight.kappa) < lim))
    return fail("boresight_deg: each angle must be within +-10 deg (a misalignment, not a mounting)");
  if (!(std::abs(delay_s) < 1.0)) return fail("delay_s must be within +-1 s");
  const Distortion& d = distortion;
  if (!std::isfinite(d.k1) || !std::isfinite(d.k2) || !std::isfinite(d.k3) || !std::isfinite(d.p1) ||
      !std::isfinite(d.p2))
    return fail("distortion coefficients must be finite");
  return true;
}

const Eigen::Matrix3d& C_b_c0() {
  static const Eigen::Matrix3d m = R3(kPi / 2.0);
  return m;
}

Eigen::Matrix3d C_b_c(const Camera& cam) { return RotationFromOpk(cam.boresight) * C_b_c0(); }

OmegaPhiKappa BoresightFromC_b_c(const Eigen::Matrix3d& C) { return OpkFromRotation(C * C_b_c0().transpose()); }

namespace {
Eigen::Vector2d Distort(const Distortion& d, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + d.p1 * (r2 + 2 * x * x) + 2 * d.p2 * x * y,
          y * radial + d.p2 * (r2 + 2 * y * y) + 2 * d.p1 * x * y};
}
}  // namespace

Eigen::Vector2d DistortAndShift(const Camera& cam, const Eigen::Vector2d& xy_ideal) {
  if (cam.distortion.IsZero()) return xy_ideal + cam.principal_point_m;
  return Distort(cam.distortion, xy_ideal) + cam.principal_point_m;
}

Eigen::Vector2d UndistortAndCentre(const Camera& cam, const Eigen::Vector2d& xy_meas) {
  const Eigen::Vector2d target = xy_meas - cam.principal_point_m;
  if (cam.distortion.IsZero()) return target;
  // Fixed point: p <- p - (D(p) - target); contraction for realistic lens distortion.
  Eigen::Vector2d p = target;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d e = Distort(cam.distortion, p) - target;
    p -= e;
    if (e.squaredNorm() < 1e-24) break;
  }
  return p;
}

Eigen::Vector3d ImageVector_c(const Camera& cam, const Eigen::Vector2d& xy_meas) {
  const Eigen::Vector2d p = UndistortAndCentre(cam, xy_meas);
  return {p.x(), p.y(), -cam.focal_length_m};
}

bool Project_c(const Camera& cam, const Eigen::Vector3d& p_c, Eigen::Vector2d* xy_meas) {
  if (!(p_c.z() < 0.0)) return false;
  const double s = -cam.focal_length_m / p_c.z();
  *xy_meas = DistortAndShift(cam, Eigen::Vector2d(s * p_c.x(), s * p_c.y()));
  return true;
}

bool InsideFormat(const Camera& cam, const Eigen::Vector2d& xy, double margin_m) {
  return std::abs(xy.x()) <= 0.5 * cam.format_m.x() - margin_m && std::abs(xy.y()) <= 0.5 * cam.format_m.y() - margin_m;
}

}  // namespace dgpos::photo
