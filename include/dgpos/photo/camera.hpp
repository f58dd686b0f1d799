#pragma once
/// @file
/// Frame camera model: interior orientation (focal length, principal point, Brown radial and
/// decentering distortion), the mounting w.r.t. the IMU (lever arm, boresight) and the event
/// latency. Derivations and the frame definitions are in docs/photo.md §1.
///
/// Image frame c (docs/photo.md §1): origin at the perspective centre, x_c and y_c parallel to
/// the image plane of the positive (diapositive) with x_c along the flight direction, z_c
/// opposite the viewing direction (up when the camera looks down); right-handed, so y_c points
/// to the left of the flight. An image point measured at (x, y) [m] has the thesis vector
/// r_c = (x - x0, y - y0, -f) (eq. 2.1). Image coordinates are in metres inside dgpos (mm in
/// files).
///
/// Mounting: with zero boresight the camera frame is the nominal frame c0 with
/// C_b_c0 = R3(+90 deg) (x_c0 = y_b forward, y_c0 = -x_b left, z_c0 = z_b up): level flight
/// looks straight down, image x along flight. The boresight angles (ω, φ, κ) are small
/// rotations about the IMU body axes b = RFU (ω about x_b right, φ about y_b forward,
/// κ about z_b up): C_b_c = R1(ω) R2(φ) R3(κ) C_b_c0 (thesis R_c^b).
#include <string>

#include <Eigen/Core>

#include "dgpos/photo/omega_phi_kappa.hpp"

namespace dgpos::photo {

/// Brown distortion, applied to ideal (undistorted, principal-point-centred) coordinates
/// (x, y) [m], r^2 = x^2 + y^2:
///   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 x^2) + 2 p2 x y
///   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p2 (r^2 + 2 y^2) + 2 p1 x y
struct Distortion {
  double k1 = 0.0;  ///< [1/m^2]
  double k2 = 0.0;  ///< [1/m^4]
  double k3 = 0.0;  ///< [1/m^6]
  double p1 = 0.0;  ///< [1/m]
  double p2 = 0.0;  ///< [1/m]
  bool IsZero() const { return k1 == 0 && k2 == 0 && k3 == 0 && p1 == 0 && p2 == 0; }
};

struct Camera {
  double focal_length_m = 0.153;               ///< f [m]
  Eigen::Vector2d principal_point_m{0.0, 0.0};  ///< (x0, y0) [m] in the image frame
  Distortion distortion;
  Eigen::Vector2d format_m{0.23, 0.23};         ///< image format along x, y [m]
  double pixel_size_m = 15e-6;                  ///< scan/sensor pixel [m] (noise unit)
  Eigen::Vector3d l_bc_b = Eigen::Vector3d::Zero();  ///< lever arm IMU -> perspective centre [m], b = RFU
  OmegaPhiKappa boresight;                      ///< [rad], about the body axes (see file comment)
  double delay_s = 0.0;  ///< t_exposure = t_event + delay_s (thesis R_b^l(t + Δ), 6.3) [s]

  /// Checks f > 0, format > 0, |boresight| < 10 deg, |delay| < 1 s, finite values.
  bool Validate(std::string* why) const;
};

/// Nominal mounting C_b_c0 = R3(pi/2) (zero boresight).
const Eigen::Matrix3d& C_b_c0();
/// Boresight matrix C_b_c (thesis R_c^b) of a camera.
Eigen::Matrix3d C_b_c(const Camera& cam);
/// Boresight angles (about the body axes) of a C_b_c; inverse of C_b_c(). Exact.
OmegaPhiKappa BoresightFromC_b_c(const Eigen::Matrix3d& C_b_c);

/// Ideal -> measured image coordinates [m] (adds distortion and the principal point).
Eigen::Vector2d DistortAndShift(const Camera& cam, const Eigen::Vector2d& xy_ideal);
/// Measured -> ideal principal-point-centred coordinates [m] (fixed-point inversion of the
/// Brown model to 1e-12 m, at most 20 iterations).
Eigen::Vector2d UndistortAndCentre(const Camera& cam, const Eigen::Vector2d& xy_meas);
/// Thesis image vector r_c = (x - x0, y - y0, -f) [m] of a measured point, distortion removed.
Eigen::Vector3d ImageVector_c(const Camera& cam, const Eigen::Vector2d& xy_meas);
/// Collinearity: measured image coordinates [m] of a point at p_c (camera frame, [m]).
/// False when the point is behind the camera (p_c.z >= 0).
bool Project_c(const Camera& cam, const Eigen::Vector3d& p_c, Eigen::Vector2d* xy_meas);
/// True when measured coordinates lie inside the format shrunk by `margin_m` on each side.
bool InsideFormat(const Camera& cam, const Eigen::Vector2d& xy_meas, double margin_m = 0.0);

}  // namespace dgpos::photo
