#pragma once
// Private to the fusion module: the closed-loop forward pass (IMU mechanization, covariance
// propagation, ZUPT/NHC, smoother nodes, log), the alignment and the smoother/output stage
// shared by the loosely coupled (integrate.cpp) and tightly coupled (tight_coupling.cpp)
// filters. docs/fusion.md sec. 5-7 and "Tight coupling".
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/imu.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/fusion/error_model.hpp"
#include "dgpos/fusion/integrate.hpp"
#include "dgpos/fusion/kalman.hpp"
#include "dgpos/fusion/measurements.hpp"
#include "dgpos/fusion/smoother.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace dgpos::fusion::detail {

struct Alignment {
  size_t start_index = 0;
  FilterState x0;
  GpsTime static_from, static_to;
  AlignmentReport report;
};

/// Static levelling + gyrocompassing / GNSS-track heading, or in-motion alignment from the
/// GNSS track (docs/fusion.md sec. 6).
Result<Alignment> Align(const ImuSeries& imu, const GnssSolution& g, const Options& opt);

/// sd of E N U, vE vN vU, roll, pitch, heading from the INS block of P.
Eigen::Matrix<double, 9, 1> SdFromP(const Eigen::MatrixXd& P, const Eigen::Matrix3d& C_l_b);

/// The forward filter. The INS error state (layout L, n states) is the top-left block of
/// kf.P(); a caller may append further states (the tightly coupled filter's SD ambiguities):
/// they are propagated as random constants (ErrorStateKf::Predict) and left out of the
/// smoother nodes (marginalised).
class ForwardPass {
 public:
  ForwardPass(const ImuSeries& imu, const Options& opt, const StateLayout& L, const Alignment& al,
              IntegrationResult* out);

  /// Run over the IMU record. `gnss_tags` are the GNSS epochs (GNSS time tags, increasing);
  /// `gnss_update(i)` is called once for each epoch i when the IMU time reaches
  /// gnss_tags[i] - time offset, after the covariance was propagated to the current epoch.
  void Run(const std::vector<GpsTime>& gnss_tags, const std::function<void(size_t)>& gnss_update,
           const std::function<void(double)>& progress);

  /// Gated update of the whole state (H has kf.P().cols() columns). On acceptance the INS part
  /// of dx is fed back into x (and the smoother node's correction); the rest is the caller's.
  UpdateResult Apply(UpdateKind kind, const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                     bool log = true);
  /// Feed back an INS error estimate obtained outside Apply (e.g. ambiguity conditioning).
  void FeedBack(const Eigen::VectorXd& dx_ins);
  void Log(UpdateKind kind, const UpdateResult& u);
  /// Chi-square gate for `dof` degrees of freedom at Options::gate.probability.
  double Threshold(int dof);

  /// RTS smoother over the INS nodes and the time-offset output shift (fills out->smoothed,
  /// out->forward comments, memory figures). `label` names the filter in the comments.
  void Finish(const std::string& label, const std::function<void(double)>& progress);

  // State shared with the GNSS update hook.
  const Options& opt;
  const StateLayout L;
  FilterState x;
  ErrorStateKf kf;
  Eigen::Vector3d last_raw_w = Eigen::Vector3d::Zero();  ///< raw gyro rate of the last IMU epoch [rad/s]

 private:
  void Propagate();
  void Record();
  const ImuSeries& imu_;
  IntegrationResult* out_;
  size_t k_start_ = 0;
  GpsTime s0_, s1_;
  std::vector<SmootherNode> nodes_;
  std::vector<double> offset_at_;
  ins::Mechanizer mech_;
  Eigen::MatrixXd Phi_node_, Phi_, Qd_, P_minus_;
  Eigen::VectorXd dx_sum_;
  Eigen::Vector3d acc_w_ = Eigen::Vector3d::Zero(), acc_f_ = Eigen::Vector3d::Zero();
  double acc_dt_ = 0.0;
  bool updated_ = false;
  std::vector<int> rejects_;
  std::vector<double> thr_;
};

}  // namespace dgpos::fusion::detail
