#pragma once
/// @file
/// The error-state model of the INS (docs/fusion.md sec. 2–4): state layout, the continuous
/// time F and G of the phi-angle error model in l = ENU, and its discretisation (Phi, Qd).
///
/// Error convention (estimate minus truth): dr_l = r^ - r [m, ENU], dv_l = v^ - v [m/s, ENU],
/// attitude phi with C_l_b = (I + [phi x]) C^_l_b (true = Exp(phi) * estimate), db = b^ - b.
#include <Eigen/Core>

#include "dgpos/fusion/nav_state.hpp"
#include "dgpos/fusion/options.hpp"

namespace dgpos::fusion {

/// Indices of the error states. The first 15 are always there.
struct StateLayout {
  static constexpr int kPos = 0, kVel = 3, kAtt = 6, kBg = 9, kBa = 12;
  int sg = -1, sa = -1;  ///< gyro / accel scale factors (or -1)
  int lever = -1;        ///< lever arm (or -1)
  int toff = -1;         ///< time offset (or -1)
  int n = 15;
  static StateLayout From(const StateOptions& o);
};

/// Mean sensor outputs over a propagation step, bias- and scale-corrected, b = RFU.
struct MeanSensors {
  Eigen::Vector3d omega_ib_b = Eigen::Vector3d::Zero();  ///< [rad/s]
  Eigen::Vector3d f_ib_b = Eigen::Vector3d::Zero();      ///< [m/s^2]
};

/// Continuous-time F (n x n) and G (n x p) with white-noise vector
/// w = [gyro ARW(3), accel VRW(3), gyro bias(3), accel bias(3), scale factors(6 if any)];
/// docs/fusion.md eq. (2.1)–(2.6). Q (p x p, diagonal: only its diagonal is used) from `spec`.
struct ContinuousModel {
  Eigen::MatrixXd F, G, Q;
  /// G Q G^T (n x n); filled by BuildContinuousModel from the block structure, computed by
  /// Discretize when empty.
  Eigen::MatrixXd W;
};
ContinuousModel BuildContinuousModel(const StateLayout& L, const FilterState& x, const MeanSensors& s,
                                     const ImuErrorSpec& spec);

/// Discretisation over dt [s]: Phi = exp(F dt), Qd = int_0^dt Phi(s) G Q G^T Phi(s)^T ds.
/// kVanLoan: exact for constant F (Van Loan 1978, matrix exponential of the 2n block matrix);
/// kTaylor2: Phi = I + F dt + (F dt)^2 / 2 (error <= |F dt|^3 / 6 e^|F dt|), and Qd from the
/// Taylor series of the Van Loan integral to dt^3: W dt + (F W + W F^T) dt^2/2 +
/// (F^2 W + 2 F W F^T + W F^T^2) dt^3/6 with W = G Q G^T (docs/fusion.md eq. 4.2–4.3).
void Discretize(const ContinuousModel& m, double dt, PhiMethod method, Eigen::MatrixXd* Phi,
                Eigen::MatrixXd* Qd);

/// Feed an estimated error vector back into the navigation state (closed loop): r -= dr,
/// v -= dv, C_l_b = Exp(phi) C_l_b, biases, scale factors, lever arm, time offset -= theirs.
void ApplyCorrection(const StateLayout& L, const Eigen::VectorXd& dx, FilterState* x);

/// The inverse: the estimate that has error dx w.r.t. `truth` (tests, Jacobian checks).
FilterState InjectError(const StateLayout& L, const FilterState& truth, const Eigen::VectorXd& dx);

}  // namespace dgpos::fusion
