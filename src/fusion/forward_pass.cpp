// The closed-loop forward pass, alignment and smoother/output stage shared by the loosely and
// tightly coupled filters: docs/fusion.md sec. 5-7.
#include "forward_pass.hpp"

#include <algorithm>
#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion::detail {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

geodesy::Geodetic Geo(const GnssFix& f) { return {f.lat_rad, f.lon_rad, f.h_m}; }

/// ENU velocity of the antenna from the fixes around index i (central difference) [m/s].
Vector3d TrackVelocity(const GnssSolution& g, size_t i) {
  if (g.fixes[i].v_enu_mps) return *g.fixes[i].v_enu_mps;
  const size_t a = i > 0 ? i - 1 : i, b = i + 1 < g.fixes.size() ? i + 1 : i;
  if (a == b) return Vector3d::Zero();
  return geodesy::EnuOffset(Geo(g.fixes[a]), Geo(g.fixes[b])) / SecondsBetween(g.fixes[b].t, g.fixes[a].t);
}

/// C_l_b with the body up axis along `up_b` (unit, b = RFU) and the body forward axis
/// pointing to heading `heading` (clockwise from north) once levelled.
Matrix3d LevelledAttitude(const Vector3d& up_b, double heading) {
  const Vector3d y_b(0, 1, 0);
  const Vector3d fwd_b = (y_b - y_b.dot(up_b) * up_b).normalized();
  const Vector3d right_b = fwd_b.cross(up_b);
  Matrix3d M_b, M_l;
  M_b << fwd_b, up_b, right_b;
  const Vector3d fwd_l(std::sin(heading), std::cos(heading), 0), up_l(0, 0, 1);
  M_l << fwd_l, up_l, fwd_l.cross(up_l);
  return M_l * M_b.transpose();
}

double HeadingOf(const Matrix3d& C_l_b) { return RollPitchHeadingFromC_l_b(C_l_b).heading; }

TrajectoryRecord ToRecord(const FilterState& x) { return ins::RecordFromNavState(x); }

FilterState FromRecord(const TrajectoryRecord& r) {
  FilterState x;
  static_cast<ins::NavState&>(x) = ins::NavStateFromRecord(r);
  return x;
}

/// Static start detected from the GNSS positions: the leading run of fixes that stay within
/// static_speed * dt of the first one.
bool DetectStatic(const GnssSolution& g, const AlignmentOptions& a, GpsTime* from, GpsTime* to) {
  if (g.fixes.size() < 3) return false;
  size_t i = 1;
  while (i < g.fixes.size()) {
    const double dt = SecondsBetween(g.fixes[i].t, g.fixes[i - 1].t);
    const double d = geodesy::EnuOffset(Geo(g.fixes[i - 1]), Geo(g.fixes[i])).head<2>().norm();
    if (d > a.static_speed_mps * dt + 3.0 * g.fixes[i].sd_enu_m.head<2>().norm()) break;
    ++i;
  }
  *from = g.fixes.front().t;
  *to = g.fixes[i - 1].t;
  return SecondsBetween(*to, *from) >= a.min_static_s;
}

}  // namespace

/// sd of position (E,N,U), velocity (E,N,U), roll, pitch, heading from the error covariance
/// (docs/fusion.md eq. 5.9: phi_E/N projected on the horizontal forward/right axes).
Eigen::Matrix<double, 9, 1> SdFromP(const MatrixXd& P, const Matrix3d& C_l_b) {
  Eigen::Matrix<double, 9, 1> sd;
  for (int k = 0; k < 6; ++k) sd(k) = std::sqrt(std::max(0.0, P(k, k)));
  const double psi = HeadingOf(C_l_b);
  const Eigen::Vector2d f(std::sin(psi), std::cos(psi)), r(std::cos(psi), -std::sin(psi));
  const Eigen::Matrix2d Pa = P.block<2, 2>(StateLayout::kAtt, StateLayout::kAtt);
  sd(6) = std::sqrt(std::max(0.0, f.dot(Pa * f)));
  sd(7) = std::sqrt(std::max(0.0, r.dot(Pa * r)));
  sd(8) = std::sqrt(std::max(0.0, P(StateLayout::kAtt + 2, StateLayout::kAtt + 2)));
  return sd;
}


Result<Alignment> Align(const ImuSeries& imu, const GnssSolution& g, const Options& opt) {
  Alignment al;
  const AlignmentOptions& ao = opt.alignment;
  GpsTime s0 = ao.static_from, s1 = ao.static_to;
  bool have_static = ao.HasStaticWindow();
  if (!have_static && ao.auto_static) have_static = DetectStatic(g, ao, &s0, &s1);
  if (have_static) {
    s0 = std::max(s0, imu.samples.front().t);
    s1 = std::min(s1, imu.samples.back().t);
    have_static = SecondsBetween(s1, s0) >= ao.min_static_s;
  }
  // First fix at speed (after the static window when there is one).
  size_t ic = 0;
  bool found = false;
  for (size_t i = 1; i + 1 < g.fixes.size(); ++i) {
    if (g.fixes[i].t < imu.samples.front().t || (have_static && g.fixes[i].t <= s1)) continue;
    if (TrackVelocity(g, i).head<2>().norm() >= ao.course_min_speed_mps) {
      ic = i;
      found = true;
      break;
    }
  }
  const double lat0 = g.fixes.front().lat_rad;
  const double gc_err = opt.imu.gyro_bias_sd / (geodesy::kOmegaIe * std::cos(lat0));
  const bool gyrocompass = have_static && gc_err < 3.0 * kDeg;
  if (!found && !gyrocompass)
    return Error{"", 0, "alignment",
                 "the GNSS track never reaches alignment.course_min_speed_mps and the gyros are too poor for "
                 "gyrocompassing: no heading"};
  const Vector3d v_c = found ? TrackVelocity(g, ic) : Vector3d::Zero();
  const double course = std::atan2(v_c.x(), v_c.y());

  if (have_static) {
    Vector3d sum_f = Vector3d::Zero(), sum_w = Vector3d::Zero();
    double T = 0.0;
    size_t k0 = 0, k1 = 0;
    for (size_t k = 1; k < imu.size(); ++k) {
      const ImuSample& s = imu.samples[k];
      if (s.t <= s0 || s.t > s1) continue;
      if (k0 == 0) k0 = k - 1;
      k1 = k;
      sum_f += s.dv_b;
      sum_w += s.dtheta_b;
      T += SecondsBetween(s.t, imu.samples[k - 1].t);
    }
    const Vector3d f_mean = sum_f / T, w_mean = sum_w / T;
    const Vector3d up_b = f_mean.normalized();
    // Gyrocompassing accuracy ~ gyro bias / (omega_ie cos lat) (thesis 6.4): refuse it when
    // the specified bias makes it worse than 3 deg and take the heading from the GNSS track.
    const double lat = lat0;
    double heading0;
    Vector3d bg0 = Vector3d::Zero();
    std::string note;
    if (gyrocompass) {
      // Gyrocompassing: the horizontal Earth rate points north.
      const Matrix3d C0 = LevelledAttitude(up_b, 0.0);
      const Vector3d w_l = C0 * w_mean;
      heading0 = WrapPi(-std::atan2(w_l.x(), w_l.y()));  // north direction relative to heading 0
      al.report.method = "static levelling + gyrocompassing";
      note = "gyrocompassing error ~ " + std::to_string(gc_err / kDeg) + " deg";
    } else {
      // Gyro bias from the static mean (Earth rate removed with the track heading below),
      // heading carried back from the first GNSS course at speed through the gyro yaw.
      Matrix3d C = LevelledAttitude(up_b, 0.0);
      const Vector3d wie_l = geodesy::omega_ie_l(lat);
      bg0 = w_mean - C.transpose() * wie_l;  // provisional (heading 0), refined below
      for (int pass = 0; pass < 2; ++pass) {
        C = LevelledAttitude(up_b, 0.0);
        for (size_t k = k1 + 1; k < imu.size() && imu.samples[k].t <= g.fixes[ic].t; ++k) {
          const double dt = SecondsBetween(imu.samples[k].t, imu.samples[k - 1].t);
          C = ExpSO3(-wie_l * dt) * C * ExpSO3(imu.samples[k].dtheta_b - bg0 * dt);
        }
        heading0 = WrapPi(course - HeadingOf(C));
        bg0 = w_mean - LevelledAttitude(up_b, heading0).transpose() * wie_l;
      }
      al.report.method = "static levelling + heading from the GNSS track";
      note = "gyrocompassing not used: gyro bias sd " + std::to_string(opt.imu.gyro_bias_sd / kDegPerHour) +
             " deg/h gives ~" + std::to_string(gc_err / kDeg) + " deg azimuth error";
    }
    al.start_index = k0;
    FilterState& x = al.x0;
    x.t = imu.samples[k0].t;
    x.C_l_b = LevelledAttitude(up_b, heading0);
    x.b_g = bg0;
    // The magnitude of the mean specific force vs normal gravity gives the accelerometer bias
    // along the up axis (the horizontal ones are inseparable from tilt: levelling, thesis 6.4).
    x.b_a = up_b * (f_mean.norm() - geodesy::NormalGravity_l(g.fixes.front().lat_rad, g.fixes.front().h_m).norm());
    x.l_ba_b = opt.l_ba_b;
    x.time_offset_s = opt.time_offset_s;
    // Position: the fix nearest to the start, minus the lever arm.
    size_t best = 0;
    for (size_t i = 0; i < g.fixes.size(); ++i)
      if (std::abs(g.fixes[i].t - x.t) < std::abs(g.fixes[best].t - x.t)) best = i;
    const geodesy::Geodetic p =
        geodesy::FromEnuOffset(Geo(g.fixes[best]), -(x.C_l_b * x.l_ba_b));
    x.lat = p.lat;
    x.lon = p.lon;
    x.h = p.h;
    al.static_from = s0;
    al.static_to = s1;
    al.report.note = note;
    al.report.gyro_bias_rad_s = bg0;
    al.report.accel_bias_mps2 = x.b_a;
  } else {
    // In motion (thesis 6.4): heading from the GNSS track, pitch from the climb angle, roll 0.
    const GnssFix& f = g.fixes[ic];
    size_t k0 = 0;
    while (k0 + 1 < imu.size() && imu.samples[k0].t < f.t) ++k0;
    FilterState& x = al.x0;
    x.t = imu.samples[k0].t;
    RollPitchHeading rph;
    rph.heading = Wrap2Pi(course);
    rph.pitch = std::atan2(v_c.z(), v_c.head<2>().norm());
    x.C_l_b = C_l_b_FromRollPitchHeading(rph);
    x.v_eb_l = v_c;
    x.l_ba_b = opt.l_ba_b;
    x.time_offset_s = opt.time_offset_s;
    const geodesy::Geodetic p = geodesy::FromEnuOffset(
        Geo(f), v_c * SecondsBetween(x.t, f.t) - x.C_l_b * x.l_ba_b);
    x.lat = p.lat;
    x.lon = p.lon;
    x.h = p.h;
    al.start_index = k0;
    al.static_from = al.static_to = x.t;
    al.report.method = "in motion: heading from the GNSS track, pitch from the climb angle";
  }
  const RollPitchHeading a = RollPitchHeadingFromC_l_b(al.x0.C_l_b);
  al.report.start = al.x0.t;
  al.report.static_from = al.static_from;
  al.report.static_to = al.static_to;
  al.report.roll_rad = a.roll;
  al.report.pitch_rad = a.pitch;
  al.report.heading_rad = a.heading;
  al.report.heading_sd_rad = opt.initial.heading_rad;
  return al;
}


ForwardPass::ForwardPass(const ImuSeries& imu, const Options& o, const StateLayout& layout, const Alignment& al,
                         IntegrationResult* out)
    : opt(o),
      L(layout),
      x(al.x0),
      kf(layout.n),
      imu_(imu),
      out_(out),
      k_start_(al.start_index),
      s0_(al.static_from),
      s1_(al.static_to),
      mech_(al.x0, [] {
        ins::MechanizerOptions m;
        m.max_dt_s = 10.0;  // longer IMU gaps are reported (imu_gaps) and integrated across
        return m;
      }()) {
  const int n = L.n;
  MatrixXd& P = kf.P();
  const InitialSd& i = opt.initial;
  auto set = [&](int at, int cnt, double sd) {
    for (int k = 0; k < cnt; ++k) P(at + k, at + k) = sd * sd;
  };
  set(StateLayout::kPos, 3, i.position_m);
  set(StateLayout::kVel, 3, i.velocity_mps);
  set(StateLayout::kAtt, 2, i.roll_pitch_rad);
  set(StateLayout::kAtt + 2, 1, i.heading_rad);
  set(StateLayout::kBg, 3, std::max(opt.imu.gyro_bias_sd, 1e-9));
  set(StateLayout::kBa, 3, std::max(opt.imu.accel_bias_sd, 1e-9));
  if (L.sg >= 0) {
    set(L.sg, 3, std::max(opt.imu.gyro_sf_sd, 1e-9));
    set(L.sa, 3, std::max(opt.imu.accel_sf_sd, 1e-9));
  }
  if (L.lever >= 0) set(L.lever, 3, i.lever_arm_m);
  if (L.toff >= 0) set(L.toff, 1, i.time_offset_s);
  Phi_node_ = MatrixXd::Identity(n, n);
  P_minus_ = kf.P();
  dx_sum_ = VectorXd::Zero(n);
  rejects_.assign(16, 0);
  {
    std::vector<GpsTime> ts(imu.size());
    for (size_t k = 0; k < imu.size(); ++k) ts[k] = imu.samples[k].t;
    out_->imu_gaps = FindGaps(ts, MedianInterval(ts), 1.5);
  }
  out_->alignment = al.report;
}

double ForwardPass::Threshold(int dof) {
  if (static_cast<int>(thr_.size()) <= dof) thr_.resize(dof + 1, -1.0);
  if (thr_[dof] < 0.0) thr_[dof] = ChiSquareQuantile(opt.gate.probability, std::min(dof, 100));
  return thr_[dof];
}

void ForwardPass::Propagate() {
  if (acc_dt_ <= 0.0) return;
  MeanSensors ms{acc_w_ / acc_dt_, acc_f_ / acc_dt_};
  const ContinuousModel m = BuildContinuousModel(L, x, ms, opt.imu);
  Discretize(m, acc_dt_, opt.phi, &Phi_, &Qd_);
  kf.Predict(Phi_, Qd_);
  if (opt.smooth) Phi_node_ = Phi_ * Phi_node_;
  acc_w_.setZero();
  acc_f_.setZero();
  acc_dt_ = 0.0;
}

void ForwardPass::Record() {
  TrajectoryRecord r = ToRecord(x);
  r.sd = SdFromP(kf.P(), x.C_l_b);
  out_->forward.records.push_back(r);
  offset_at_.push_back(x.time_offset_s);
}

void ForwardPass::Log(UpdateKind kind, const UpdateResult& u) {
  UpdateLog lg;
  lg.t = x.t;
  lg.kind = kind;
  lg.dim = static_cast<int>(u.innovation.size());
  for (int k = 0; k < std::min(lg.dim, 3); ++k) {
    lg.innovation(k) = u.innovation(k);
    lg.innovation_sd(k) = std::sqrt(u.S(k, k));
  }
  lg.nis = u.nis;
  lg.threshold = u.threshold;
  lg.accepted = u.accepted;
  lg.forced = u.forced;
  const MatrixXd& P = kf.P();
  lg.sd_horizontal_m = std::sqrt(P(0, 0) + P(1, 1));
  lg.sd_heading_rad = std::sqrt(P(8, 8));
  lg.sd_level_rad = std::sqrt(0.5 * (P(6, 6) + P(7, 7)));
  out_->log.push_back(lg);
}

void ForwardPass::FeedBack(const VectorXd& dx_ins) {
  ApplyCorrection(L, dx_ins, &x);
  dx_sum_ += dx_ins;
  updated_ = true;
}

UpdateResult ForwardPass::Apply(UpdateKind kind, const VectorXd& z, const MatrixXd& H, const MatrixXd& R, bool log) {
  const int d = static_cast<int>(z.size());
  int& rej = rejects_[static_cast<int>(kind)];
  const bool force = rej >= opt.gate.max_consecutive_rejects;
  UpdateResult u = kf.Update(z, H, R, Threshold(d), force);
  if (u.accepted) {
    rej = 0;
    FeedBack(u.dx.head(L.n));
  } else {
    ++rej;
  }
  if (log) Log(kind, u);
  return u;
}

void ForwardPass::Run(const std::vector<GpsTime>& gnss_tags, const std::function<void(size_t)>& gnss_update,
                      const std::function<void(double)>& progress) {
  const int n = L.n;
  const size_t n_out = imu_.size() - k_start_;
  out_->forward.records.reserve(n_out);
  offset_at_.reserve(n_out);
  // First node at the start epoch.
  nodes_.push_back({x.t, 0, MatrixXd::Identity(n, n), kf.P().topLeftCorner(n, n), kf.P().topLeftCorner(n, n),
                    VectorXd::Zero(n)});
  Record();

  size_t gi = 0;
  auto gnss_due = [&] { return gi < gnss_tags.size() && gnss_tags[gi] - SecondsToNs(x.time_offset_s) <= x.t; };
  while (gnss_due()) ++gi;
  GpsTime last_zupt = x.t, last_nhc = x.t, last_node = x.t;
  const size_t progress_every = std::max<size_t>(1, imu_.size() / 200);

  for (size_t k = k_start_ + 1; k < imu_.size(); ++k) {
    const ImuSample& s = imu_.samples[k];
    const double dt = SecondsBetween(s.t, imu_.samples[k - 1].t);
    const ImuSample c = CorrectIncrements(x, s, dt);
    if (mech_.Step(c) != ins::StepStatus::kOk) {
      mech_.SetTime(s.t);  // a gap beyond max_dt_s: listed in imu_gaps, motion in it is lost
      mech_.ResetHistory();
    }
    static_cast<ins::NavState&>(x) = mech_.state();
    acc_w_ += c.dtheta_b;
    acc_f_ += c.dv_b;
    acc_dt_ += dt;
    last_raw_w = s.dtheta_b / dt;

    const bool in_static = x.t > s0_ && x.t <= s1_;
    const bool g_due = gnss_due();
    const bool zupt_due = opt.zupt && in_static && SecondsBetween(x.t, last_zupt) >= opt.zupt_interval_s - 1e-9;
    const bool nhc_due = opt.nhc.enabled && !in_static && x.v_eb_l.norm() >= opt.nhc.min_speed_mps &&
                         SecondsBetween(x.t, last_nhc) >= opt.nhc.interval_s - 1e-9;
    const bool node_due =
        SecondsBetween(x.t, last_node) >= opt.smoother_node_interval_s - 1e-9 || k + 1 == imu_.size();
    if (acc_dt_ >= opt.propagation_interval_s - 1e-9 || g_due || zupt_due || nhc_due || node_due) Propagate();

    const bool any_due = g_due || zupt_due || nhc_due || node_due;
    if (any_due) {
      P_minus_ = kf.P().topLeftCorner(n, n);
      dx_sum_.setZero();
    }
    updated_ = false;
    while (gnss_due()) gnss_update(gi++);
    if (zupt_due) {
      last_zupt = x.t;
      const Linearized m = Zupt(L, x);
      MatrixXd H = MatrixXd::Zero(3, kf.n());
      H.leftCols(n) = m.H;
      Apply(UpdateKind::kZupt, m.residual, H, MatrixXd(Matrix3d::Identity() * (opt.zupt_sd_mps * opt.zupt_sd_mps)));
    }
    if (nhc_due) {
      last_nhc = x.t;
      const Linearized m = Nhc(L, x, opt.nhc.C_v_b);
      MatrixXd H = MatrixXd::Zero(2, kf.n());
      H.leftCols(n) = m.H;
      Apply(UpdateKind::kNhc, m.residual, H, MatrixXd(Eigen::Matrix2d::Identity() * (opt.nhc.sd_mps * opt.nhc.sd_mps)));
    }
    if (updated_) mech_.SetState(x);
    if (updated_ || node_due) {
      nodes_.push_back({x.t, out_->forward.records.size(), Phi_node_, P_minus_, kf.P().topLeftCorner(n, n), dx_sum_});
      Phi_node_.setIdentity();
      last_node = x.t;
    }
    Record();
    if (progress && k % progress_every == 0)
      progress(0.8 * static_cast<double>(k - k_start_) / static_cast<double>(n_out));
  }
}

void ForwardPass::Finish(const std::string& label, const std::function<void(double)>& progress) {
  const int n = L.n;
  IntegrationResult& out = *out_;
  out.final_state = x;
  out.smoother_nodes = nodes_.size();
  out.smoother_bytes =
      nodes_.size() * (3 * n * n + n) * sizeof(double) + out.forward.records.size() * sizeof(TrajectoryRecord);
  out.forward.reference_point = "IMU centre";
  out.forward.comments.push_back("dgpos integrate: " + label + " forward filter, " + std::to_string(n) + " states");

  if (opt.smooth) {
    const SmoothedNodes sm = RtsSmooth(nodes_);
    if (progress) progress(0.9);
    out.smoothed.reference_point = "IMU centre";
    out.smoothed.comments.push_back("dgpos integrate: " + label + ", RTS smoothed, " + std::to_string(n) + " states");
    out.smoothed.records.resize(out.forward.records.size());
    // sd at the nodes (attitude split at the node's heading), interpolated between them.
    std::vector<Eigen::Matrix<double, 9, 1>> sd_node(nodes_.size());
    for (size_t j = 0; j < nodes_.size(); ++j)
      sd_node[j] = SdFromP(sm.P[j], out.forward.records[nodes_[j].imu_index].C_l_b);
    size_t j = 0;
    VectorXd dx(n);
    for (size_t i = 0; i < out.forward.records.size(); ++i) {
      while (j + 1 < nodes_.size() && nodes_[j + 1].imu_index <= i) ++j;
      Eigen::Matrix<double, 9, 1> sd;
      if (nodes_[j].imu_index == i || j + 1 == nodes_.size()) {
        dx = sm.dx_after[j];
        sd = sd_node[j];
      } else {
        // Between nodes the nominal runs from after-node-j to before-node-(j+1): interpolate
        // the smoothed error linearly in time (docs/fusion.md eq. 7.4).
        const double w =
            SecondsBetween(out.forward.records[i].t, nodes_[j].t) / SecondsBetween(nodes_[j + 1].t, nodes_[j].t);
        dx = (1.0 - w) * sm.dx_after[j] + w * sm.dx_before[j + 1];
        sd = (1.0 - w) * sd_node[j] + w * sd_node[j + 1];
      }
      FilterState xs = FromRecord(out.forward.records[i]);
      ApplyCorrection(L, dx, &xs);
      TrajectoryRecord r = ToRecord(xs);
      r.sd = sd;
      out.smoothed.records[i] = r;
    }
  }
  if (L.toff >= 0 || opt.time_offset_s != 0.0) {
    // Express the outputs in the GNSS (GPS) time scale (with the time-offset state, or with a
    // given fixed offset: Options::time_offset_s without the state), keeping the IMU tags: the record
    // tagged T is the state at IMU time T - offset, interpolated in the IMU-time trajectory
    // (forward: the offset estimate of that record; smoothed: the final estimate, a constant
    // state). Records whose IMU time falls outside the record are dropped. docs/fusion.md 5.4.
    auto shift = [&](const Trajectory& in, bool per_record) {
      Trajectory o;
      o.reference_point = in.reference_point;
      o.comments = in.comments;
      o.records.reserve(in.records.size());
      for (size_t i = 0; i < in.records.size(); ++i) {
        const double tau = per_record ? offset_at_[i] : x.time_offset_s;
        auto r = InterpolateTrajectory(in, in.records[i].t - SecondsToNs(tau));
        if (!r) continue;
        TrajectoryRecord rec = r.value();
        rec.t = in.records[i].t;
        o.records.push_back(rec);
      }
      o.comments.push_back(per_record ? "GPS time: state at IMU time (tag - the filter's current GNSS-IMU offset)"
                                      : "GPS time: state at IMU time (tag - estimated GNSS-IMU offset " +
                                            std::to_string(x.time_offset_s) + " s)");
      return o;
    };
    out.forward = shift(out.forward, true);
    if (opt.smooth) out.smoothed = shift(out.smoothed, false);
  }
  if (progress) progress(1.0);
}

}  // namespace dgpos::fusion::detail
