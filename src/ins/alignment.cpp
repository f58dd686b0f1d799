// Static alignment: coarse levelling + gyrocompassing, fine Kalman/ZUPT. docs/ins.md "Alignment".
#include "dgpos/ins/alignment.hpp"

#include <cmath>
#include <cstdio>

#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace dgpos::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string Fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

/// Hann-weighted mean of rates over [i0, i1) (docs/ins.md eq. (22)): the taper suppresses the
/// leakage of dither and vibration sinusoids into the mean by ~(f T)^-3.
void HannMean(const std::vector<Vector3d>& x, size_t i0, size_t i1, Vector3d* mean) {
  const double n = static_cast<double>(i1 - i0);
  Vector3d s = Vector3d::Zero();
  double w = 0.0;
  for (size_t i = i0; i < i1; ++i) {
    const double a = std::sin(kPi * (static_cast<double>(i - i0) + 0.5) / n);
    s += a * a * x[i];
    w += a * a;
  }
  *mean = s / w;
}

}  // namespace

bool AlignmentOptions::Validate(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (!(std::abs(lat) < 89.0 * kDeg)) return fail("latitude must be within +-89 deg (gyrocompassing needs Ω cos φ)");
  if (!(max_heading_sd > 0.0)) return fail("max_heading_sd must be > 0");
  if (!(gyro_bias_sd >= 0.0 && accel_bias_sd >= 0.0)) return fail("bias priors must be >= 0");
  if (!(zupt_interval_s > 0.0 && zupt_sd_mps > 0.0)) return fail("zupt interval and sd must be > 0");
  if (!(arw >= 0.0 && vrw >= 0.0)) return fail("arw and vrw must be >= 0");
  return true;
}

Matrix3d CoarseAlignment(const Vector3d& omega_ib_b, const Vector3d& f_ib_b, double lat, double h) {
  // TRIAD (docs/ins.md eq. (20)): the same orthonormal triad built from (f, ω) in b and from
  // (-γ_l, ω_ie_l) in l; C_l_b = T_l T_b^T. Exact for error-free means, including the
  // plumb-line deflection of normal gravity above the ellipsoid.
  auto triad = [](const Vector3d& f, const Vector3d& w) {
    Matrix3d T;
    T.col(0) = f.normalized();
    T.col(1) = w.cross(f).normalized();  // east
    T.col(2) = T.col(0).cross(T.col(1));  // north (for f = up)
    return T;
  };
  const Matrix3d T_l = triad(-geodesy::NormalGravity_l(lat, h), geodesy::omega_ie_l(lat));
  const Matrix3d T_b = triad(f_ib_b, omega_ib_b);
  return T_l * T_b.transpose();
}

double LatitudeFromStatic(const Vector3d& omega_ib_b, const Vector3d& f_ib_b) {
  const Vector3d u = f_ib_b.normalized();
  const double wu = omega_ib_b.dot(u);
  return std::atan2(wu, (omega_ib_b - wu * u).norm());
}

Result<AlignmentReport> Align(const ImuSeries& imu, GpsTime t0, GpsTime t1, const AlignmentOptions& opt) {
  std::string why;
  if (!opt.Validate(&why)) return Error{"", 0, "options", why};
  AlignmentReport rep;
  rep.t0 = t0;
  rep.t1 = t1;
  // Samples in (t0, t1].
  size_t i0 = 0;
  while (i0 < imu.size() && imu.samples[i0].t <= t0) ++i0;
  size_t i1 = i0;
  while (i1 < imu.size() && imu.samples[i1].t <= t1) ++i1;
  if (i0 == 0 && i0 < imu.size()) ++i0;  // the first sample has no known interval start
  if (i1 <= i0 + 1) return Error{"", 0, "static", "no IMU samples in the static window"};
  const double T = SecondsBetween(imu.samples[i1 - 1].t, imu.samples[i0 - 1].t);
  if (T < 10.0) return Error{"", 0, "static", Fmt("static window of %.1f s is too short (need >= 10 s)", T)};
  const size_t n = i1 - i0;
  rep.samples = n;
  std::vector<Vector3d> w(n), f(n);
  for (size_t k = 0; k < n; ++k) {
    const ImuSample& s = imu.samples[i0 + k];
    const double dt = SecondsBetween(s.t, imu.samples[i0 + k - 1].t);
    w[k] = s.dtheta_b / dt;
    f[k] = s.dv_b / dt;
  }
  HannMean(w, 0, n, &rep.omega_ib_b);
  HannMean(f, 0, n, &rep.f_ib_b);
  const double g = geodesy::NormalGravity_l(opt.lat, opt.h).norm();
  // |f| must be gravity within what accelerometer errors allow (2 % covers consumer MEMS
  // scale factors; a moving vehicle or a unit error shows up far beyond that).
  if (std::abs(rep.f_ib_b.norm() - g) > 0.02 * g + 3.0 * opt.accel_bias_sd)
    return Error{"", 0, "static",
                 Fmt("mean specific force %.4f m/s^2 differs from gravity %.4f m/s^2: not static or wrong units",
                     rep.f_ib_b.norm(), g)};
  // Noise of the means from Hann-weighted block means (docs/ins.md eq. (23)).
  const double Tb = std::min(10.0, T / 8.0);
  const size_t nb_samples = std::max<size_t>(4, static_cast<size_t>(Tb / (T / static_cast<double>(n))));
  const size_t nb = n / nb_samples;
  Vector3d sw = Vector3d::Zero(), sf = Vector3d::Zero();
  double max_dev = 0.0;
  for (size_t b = 0; b < nb; ++b) {
    Vector3d mw, mf;
    HannMean(w, b * nb_samples, (b + 1) * nb_samples, &mw);
    HannMean(f, b * nb_samples, (b + 1) * nb_samples, &mf);
    sw += (mw - rep.omega_ib_b).cwiseAbs2();
    sf += (mf - rep.f_ib_b).cwiseAbs2();
    max_dev = std::max(max_dev, (mf - rep.f_ib_b).norm());
  }
  if (max_dev > 0.05)
    return Error{"", 0, "static", Fmt("specific force varies by %.3f m/s^2 between 10-s blocks: the IMU moved", max_dev)};
  const double Tblock = Tb;
  sw /= static_cast<double>(nb - 1);
  sf /= static_cast<double>(nb - 1);
  rep.sd_omega_mean = (sw / static_cast<double>(nb)).cwiseSqrt();
  rep.sd_f_mean = (sf / static_cast<double>(nb)).cwiseSqrt();
  rep.arw = std::sqrt(sw.mean() * Tblock / 1.5);
  rep.vrw = std::sqrt(sf.mean() * Tblock / 1.5);

  // Coarse alignment and its predicted errors (docs/ins.md eq. (21)).
  const Matrix3d C = CoarseAlignment(rep.omega_ib_b, rep.f_ib_b, opt.lat, opt.h);
  const double wh = geodesy::kOmegaIe * std::cos(opt.lat);
  rep.expected_horizontal_rate = wh;
  const Vector3d w_l = C * rep.omega_ib_b;
  rep.measured_horizontal_rate = std::hypot(w_l.x(), w_l.y());
  const double sd_w_h = std::sqrt(0.5 * (rep.sd_omega_mean.x() * rep.sd_omega_mean.x() +
                                         rep.sd_omega_mean.y() * rep.sd_omega_mean.y()));
  const double sd_f_h = std::sqrt(0.5 * (rep.sd_f_mean.x() * rep.sd_f_mean.x() + rep.sd_f_mean.y() * rep.sd_f_mean.y()));
  const double sd_tilt = std::sqrt(sd_f_h * sd_f_h + opt.accel_bias_sd * opt.accel_bias_sd) / g;
  const double sd_az_gyro = std::sqrt(sd_w_h * sd_w_h + opt.gyro_bias_sd * opt.gyro_bias_sd) / wh;
  const double sd_az = std::hypot(sd_az_gyro, std::tan(opt.lat) * sd_tilt);
  rep.coarse.C_l_b = C;
  rep.coarse.rph = RollPitchHeadingFromC_l_b(C);
  rep.coarse.sd = Vector3d(sd_tilt, sd_tilt, sd_az);
  rep.heading_valid = sd_az <= opt.max_heading_sd;
  if (!rep.heading_valid) {
    rep.message = sd_az < kPi ? Fmt("gyros too noisy for gyrocompassing: predicted azimuth 1-sigma %.2f deg", sd_az / kDeg)
                              : std::string("gyros too noisy for gyrocompassing: predicted azimuth 1-sigma > 180 deg");
    rep.message += Fmt(" exceeds %.2f deg (white noise %.3g deg/sqrt(h) over %.0f s", opt.max_heading_sd / kDeg,
                       rep.arw / kDegPerSqrtHour, T);
    rep.message += Fmt(", bias prior %.3g deg/h); heading NOT determined: use an in-flight alignment "
                       "(thesis 6.4) or an external heading",
                       opt.gyro_bias_sd / kDegPerHour);
    return rep;
  }
  const double rate_err = std::abs(rep.measured_horizontal_rate - wh);
  rep.message = Fmt("coarse alignment: azimuth 1-sigma %.2f arcmin, tilt 1-sigma %.1f arcsec", sd_az / kArcmin,
                    sd_tilt / kArcsec);
  if (rate_err > 5.0 * std::hypot(sd_w_h, opt.gyro_bias_sd) + 0.05 * wh)
    rep.message += Fmt("; WARNING: horizontal gyros see %.3f deg/h, Earth rate here is %.3f deg/h",
                       rep.measured_horizontal_rate / kDegPerHour, wh / kDegPerHour);
  if (!opt.fine) return rep;

  // Fine alignment: 12-state Kalman filter (δv, ψ, ε_l, ∇_l), ZUPTs (docs/ins.md eq. (24)-(26)).
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  const double arw = opt.arw > 0.0 ? opt.arw : rep.arw;
  const double vrw = opt.vrw > 0.0 ? opt.vrw : rep.vrw;
  Mat12 P = Mat12::Zero();
  P.block<3, 3>(0, 0) = Matrix3d::Identity() * 1e-4;
  P.block<3, 3>(3, 3).diagonal() = Vector3d(sd_tilt * sd_tilt, sd_tilt * sd_tilt, sd_az * sd_az);
  P.block<3, 3>(6, 6) = Matrix3d::Identity() * (opt.gyro_bias_sd * opt.gyro_bias_sd + 1e-30);
  P.block<3, 3>(9, 9) = Matrix3d::Identity() * (opt.accel_bias_sd * opt.accel_bias_sd + 1e-30);
  NavState s0;
  s0.t = imu.samples[i0 - 1].t;
  s0.lat = opt.lat;
  s0.lon = opt.lon;
  s0.h = opt.h;
  s0.C_l_b = C;
  Mechanizer m(s0);
  Vector3d eps_l = Vector3d::Zero(), nab_l = Vector3d::Zero();
  const Vector3d W = geodesy::omega_ie_l(opt.lat);
  GpsTime last_update = s0.t;
  Vector3d f_sum = Vector3d::Zero();
  double f_time = 0.0;
  for (size_t k = 0; k < n; ++k) {
    ImuSample s = imu.samples[i0 + k];
    const double dt = SecondsBetween(s.t, m.state().t);
    const Matrix3d C_b_l = m.state().C_l_b.transpose();
    s.dtheta_b -= C_b_l * eps_l * dt;
    s.dv_b -= C_b_l * nab_l * dt;
    if (m.Step(s) != StepStatus::kOk) return Error{"", 0, "t", "time gap or duplicate tag inside the static window"};
    f_sum += m.last_step().f_ib_l * dt;
    f_time += dt;
    const double since = SecondsBetween(m.state().t, last_update);
    if (since + 1e-9 < opt.zupt_interval_s && k + 1 < n) continue;
    // Propagate.
    Mat12 F = Mat12::Zero();
    const Vector3d f_l = f_sum / f_time;
    F.block<3, 3>(0, 0) = -2.0 * Skew(W);
    F.block<3, 3>(0, 3) = Skew(f_l);
    F.block<3, 3>(0, 9) = Matrix3d::Identity();
    F.block<3, 3>(3, 3) = -Skew(W);
    F.block<3, 3>(3, 6) = -Matrix3d::Identity();
    const Mat12 FT = F * since;
    const Mat12 Phi = Mat12::Identity() + FT + 0.5 * FT * FT;
    Mat12 Q = Mat12::Zero();
    Q.block<3, 3>(0, 0) = Matrix3d::Identity() * vrw * vrw * since;
    Q.block<3, 3>(3, 3) = Matrix3d::Identity() * arw * arw * since;
    P = Phi * P * Phi.transpose() + Q;
    // Zero-velocity update: z = v_computed - 0.
    const Vector3d z = m.state().v_eb_l;
    const Eigen::Matrix<double, 3, 12> H = (Eigen::Matrix<double, 3, 12>() << Matrix3d::Identity(),
                                            Eigen::Matrix<double, 3, 9>::Zero()).finished();
    const Matrix3d S = H * P * H.transpose() + Matrix3d::Identity() * opt.zupt_sd_mps * opt.zupt_sd_mps;
    const Eigen::Matrix<double, 12, 3> K = P * H.transpose() * S.inverse();
    const Vec12 x = K * z;
    const Mat12 IKH = Mat12::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * (Matrix3d::Identity() * opt.zupt_sd_mps * opt.zupt_sd_mps) * K.transpose();
    // Closed-loop correction (docs/ins.md eq. (27)): C_true = Exp(ψ) C_computed.
    m.CorrectVelocity(-x.segment<3>(0));
    m.CorrectAttitude(x.segment<3>(3));
    eps_l += x.segment<3>(6);
    nab_l += x.segment<3>(9);
    NavState st = m.state();
    st.lat = opt.lat;
    st.lon = opt.lon;
    st.h = opt.h;
    m.SetState(st);
    last_update = m.state().t;
    f_sum.setZero();
    f_time = 0.0;
  }
  const Matrix3d Cf = m.state().C_l_b;
  rep.fine.C_l_b = Cf;
  rep.fine.rph = RollPitchHeadingFromC_l_b(Cf);
  const Matrix3d Ppsi_b = Cf.transpose() * P.block<3, 3>(3, 3) * Cf;
  rep.fine.sd = Vector3d(std::sqrt(Ppsi_b(1, 1)), std::sqrt(Ppsi_b(0, 0)), std::sqrt(P(5, 5)));
  rep.gyro_bias_b = Cf.transpose() * eps_l;
  rep.accel_bias_b = Cf.transpose() * nab_l;
  rep.fine_done = true;
  rep.message += Fmt("; fine alignment: azimuth 1-sigma %.2f arcmin, roll/pitch 1-sigma %.1f/%.1f arcsec",
                     rep.fine.sd.z() / kArcmin, rep.fine.sd.x() / kArcsec, rep.fine.sd.y() / kArcsec);
  return rep;
}

}  // namespace dgpos::ins
