// IMU error models and their application. docs/simulator.md "IMU errors".
#include "dgpos/sim/imu_errors.hpp"

#include <cmath>

#include "dgpos/core/units.hpp"
#include "dgpos/signal/kasdin.hpp"

namespace dgpos::sim {

NormalRng::NormalRng(uint64_t seed) : engine_(seed) {}

double NormalRng::Uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }

double NormalRng::operator()() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u1;
  do {
    u1 = Uniform();
  } while (u1 <= 0.0);
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  have_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

namespace {

bool TriadIsZero(const TriadErrors& e) {
  return e.bias.isZero(0.0) && e.gm_sigma == 0.0 && e.scale.isZero(0.0) && e.nonorth.isZero(0.0) &&
         e.white == 0.0 && e.powerlaw_sigma.isZero(0.0) && e.quantum == 0.0 && e.vibration.isZero(0.0);
}

bool TriadValid(const TriadErrors& e, const char* name, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = std::string(name) + ": " + w;
    return false;
  };
  if (!e.bias.allFinite() || !e.scale.allFinite() || !e.nonorth.allFinite() || !e.vibration.allFinite())
    return fail("non-finite bias/scale/nonorth/vibration");
  if (!(e.gm_sigma >= 0.0)) return fail("gm_sigma must be >= 0");
  if (!(e.gm_tau_s > 0.0)) return fail("gm_tau_s must be > 0");
  if (!(e.white >= 0.0)) return fail("white noise must be >= 0");
  if (!(e.quantum >= 0.0)) return fail("quantum must be >= 0");
  if (!(e.powerlaw_sigma.array() >= 0.0).all()) return fail("powerlaw_sigma must be >= 0");
  if (!(e.powerlaw_gamma.array().abs() <= 3.0).all()) return fail("powerlaw_gamma must be in [-3, 3]");
  return true;
}

/// Seeds of the independent streams (docs/simulator.md "Seeds"): seed * 1000 + stream.
enum Stream : uint64_t {
  kGyroGm = 1, kAccelGm, kGyroWhite, kAccelWhite, kGyroPowerlaw, kAccelPowerlaw, kDitherPhase, kVibPhase
};
uint64_t StreamSeed(uint64_t seed, uint64_t stream) { return seed * 1000003ULL + stream * 7919ULL; }

/// Exact integral of A sin(2π f t + p) over (t0, t1] [unit * s].
double SinIncrement(double A, double f, double p, double t0, double t1) {
  const double w = kTwoPi * f;
  return A / w * (std::cos(w * t0 + p) - std::cos(w * t1 + p));
}

}  // namespace

bool ImuErrorModel::IsIdeal() const {
  return TriadIsZero(gyro) && TriadIsZero(accel) && dither_amplitude == 0.0 && delay_s == 0.0;
}

bool ImuErrorModel::Validate(std::string* why) const {
  if (!TriadValid(gyro, "gyro", why) || !TriadValid(accel, "accel", why)) return false;
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  for (double f : dither_hz)
    if (!(f > 0.0)) return fail("dither_hz must be > 0");
  if (!(dither_amplitude >= 0.0)) return fail("dither amplitude must be >= 0");
  if (!(vibration_hz > 0.0)) return fail("vibration_hz must be > 0");
  if (!(vibration_ground_scale >= 0.0)) return fail("vibration_ground_scale must be >= 0");
  if (!(std::abs(delay_s) < 1.0)) return fail("delay_s must be within (-1, 1) s");
  return true;
}

double GradeRateHz(const std::string& grade) { return grade == "navigation" ? 64.0 : 100.0; }

std::optional<ImuErrorModel> GradeModel(const std::string& grade) {
  ImuErrorModel m;
  auto nonorth = [](double a) {
    Eigen::Matrix3d n;
    n << 0.0, a, -a, -a, 0.0, a, a, -a, 0.0;
    return n;
  };
  if (grade == "ideal") return m;
  if (grade == "navigation") {  // Litton LTN-90-100-like (thesis ch. 3, 4, 7)
    m.gyro.bias = Eigen::Vector3d(0.003, -0.002, 0.004) * kDegPerHour;
    m.gyro.gm_sigma = 0.002 * kDegPerHour;
    m.gyro.gm_tau_s = 3600.0;
    m.gyro.scale = Eigen::Vector3d(5, -4, 3) * kPpm;
    m.gyro.nonorth = nonorth(2.0 * kArcsec);
    m.gyro.white = 0.002 * kDegPerSqrtHour;
    m.gyro.powerlaw_gamma = Eigen::Vector3d(-2.0, -2.0, -2.0);
    m.gyro.powerlaw_sigma = Eigen::Vector3d::Constant(1.5 * kArcsec);
    m.gyro.quantum = 0.5 * kArcsec;
    // In flight the thesis' noise estimates of the LTN-90-100 in the P68C (Fig. 4.10, 7.2.1)
    // are ~20" per 64-Hz sample in pitch and azimuth and 3.6' in roll (ten times stronger):
    // a 16 Hz line of A deg/s gives A * dt * sinc(f dt) / sqrt(2) per sample, so 0.56 deg/s
    // -> 20", 6.0 deg/s -> 216" (docs/simulator.md "Vibration").
    m.gyro.vibration = Eigen::Vector3d(0.56, 6.0, 0.56) * kDegPerSec;  // roll axis (y) strongest
    m.accel.bias = Eigen::Vector3d(25.0, -20.0, 30.0) * kMicroG;
    m.accel.gm_sigma = 10.0 * kMicroG;
    m.accel.gm_tau_s = 3600.0;
    m.accel.scale = Eigen::Vector3d(50, -40, 60) * kPpm;
    m.accel.nonorth = nonorth(5.0 * kArcsec);
    m.accel.white = 10.0 * kMicroGPerSqrtHz;
    m.accel.powerlaw_sigma.setZero();
    m.accel.quantum = 0.1e-3;  // 0.1 mm/s
    m.accel.vibration = Eigen::Vector3d(0.05, 0.02, 0.1);
    m.dither_hz = {9.0, 20.0, 30.0};
    // Engines off, the thesis finds 1-2" per sample in pitch and azimuth (white + its
    // derivative, Fig. 4.10): residual dither lines of 0.02 deg/s (~1.2" per sample for the
    // three lines) with the 1.5" gamma = -2 term; docs/simulator.md "Dither".
    m.dither_amplitude = 0.02 * kDegPerSec;
    m.delay_s = 0.055;
    return m;
  }
  if (grade == "tactical") {  // C-MIGITS II-like quartz rate sensors (thesis 4.5)
    m.gyro.bias = Eigen::Vector3d(1.0, -0.8, 1.2) * kDegPerHour;
    m.gyro.gm_sigma = 0.5 * kDegPerHour;
    m.gyro.gm_tau_s = 600.0;
    m.gyro.scale = Eigen::Vector3d(150, -100, 120) * kPpm;
    m.gyro.nonorth = nonorth(20.0 * kArcsec);
    m.gyro.white = 0.3 * kDegPerSqrtHour;
    m.gyro.powerlaw_sigma.setZero();
    m.gyro.quantum = 0.0;
    m.gyro.vibration = Eigen::Vector3d(0.01, 0.1, 0.01) * kDegPerSec;
    m.accel.bias = Eigen::Vector3d(300.0, -250.0, 400.0) * kMicroG;
    m.accel.gm_sigma = 100.0 * kMicroG;
    m.accel.gm_tau_s = 600.0;
    m.accel.scale = Eigen::Vector3d(300, -200, 250) * kPpm;
    m.accel.nonorth = nonorth(20.0 * kArcsec);
    m.accel.white = 100.0 * kMicroGPerSqrtHz;
    m.accel.vibration = Eigen::Vector3d(0.05, 0.02, 0.1);
    m.delay_s = 0.0;
    return m;
  }
  if (grade == "consumer") {  // automotive/consumer MEMS
    m.gyro.bias = Eigen::Vector3d(30.0, -20.0, 25.0) * kDegPerHour;
    m.gyro.gm_sigma = 10.0 * kDegPerHour;
    m.gyro.gm_tau_s = 300.0;
    m.gyro.scale = Eigen::Vector3d(1000, -800, 1200) * kPpm;
    m.gyro.nonorth = nonorth(100.0 * kArcsec);
    m.gyro.white = 0.5 * kDegPerSqrtHour;
    m.gyro.powerlaw_sigma.setZero();
    m.gyro.quantum = 0.0;
    m.gyro.vibration = Eigen::Vector3d(0.02, 0.2, 0.02) * kDegPerSec;
    m.accel.bias = Eigen::Vector3d(2000.0, -1500.0, 3000.0) * kMicroG;
    m.accel.gm_sigma = 500.0 * kMicroG;
    m.accel.gm_tau_s = 300.0;
    m.accel.scale = Eigen::Vector3d(2000, -1500, 2500) * kPpm;
    m.accel.nonorth = nonorth(100.0 * kArcsec);
    m.accel.white = 200.0 * kMicroGPerSqrtHz;
    m.accel.vibration = Eigen::Vector3d(0.1, 0.05, 0.2);
    return m;
  }
  return std::nullopt;
}

namespace {

double VibrationLevel(const std::vector<VibrationWindow>& wins, GpsTime t) {
  for (const auto& w : wins)
    if (t >= w.from && t < w.to) return w.level;
  return 0.0;
}

/// Errors of one triad added to `incr` (n x 3, increments), in place; t_s: seconds of
/// each sample end since the first tag; dt: each sample's interval [s].
void ApplyTriad(const TriadErrors& e, std::vector<Eigen::Vector3d>* incr, const std::vector<double>& dt,
                const std::vector<double>& t0, const std::vector<double>& t1, const std::vector<double>& vib_level,
                double vib_hz, uint64_t seed, uint64_t gm_stream, uint64_t white_stream, uint64_t pl_stream,
                uint64_t vib_stream) {
  const size_t n = incr->size();
  // Deterministic scale/non-orthogonality and constant bias.
  Eigen::Matrix3d M = e.nonorth;
  M.diagonal() = e.scale;
  NormalRng gm_rng(StreamSeed(seed, gm_stream)), white_rng(StreamSeed(seed, white_stream));
  NormalRng vib_rng(StreamSeed(seed, vib_stream));
  const Eigen::Vector3d vib_phase(kTwoPi * vib_rng.Uniform(), kTwoPi * vib_rng.Uniform(), kTwoPi * vib_rng.Uniform());
  Eigen::Vector3d gm = Eigen::Vector3d::Zero();
  if (e.gm_sigma > 0.0) gm = Eigen::Vector3d(gm_rng(), gm_rng(), gm_rng()) * e.gm_sigma;
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d& d = (*incr)[i];
    const Eigen::Vector3d truth = d;
    d += M * truth + e.bias * dt[i];
    if (e.gm_sigma > 0.0) {
      const double phi = std::exp(-dt[i] / e.gm_tau_s);
      gm = phi * gm + std::sqrt(1.0 - phi * phi) * e.gm_sigma * Eigen::Vector3d(gm_rng(), gm_rng(), gm_rng());
      d += gm * dt[i];
    }
    if (e.white > 0.0) d += e.white * std::sqrt(dt[i]) * Eigen::Vector3d(white_rng(), white_rng(), white_rng());
    if (vib_level[i] > 0.0 && !e.vibration.isZero(0.0))
      for (int a = 0; a < 3; ++a) d[a] += SinIncrement(vib_level[i] * e.vibration[a], vib_hz, vib_phase[a], t0[i], t1[i]);
  }
  // 1/f^γ noise per axis (Kasdin), each axis its own sub-stream.
  for (int a = 0; a < 3; ++a) {
    if (e.powerlaw_sigma[a] == 0.0) continue;
    NormalRng rng(StreamSeed(seed, pl_stream * 10 + static_cast<uint64_t>(a)));
    std::vector<double> w(n);
    for (auto& v : w) v = rng() * e.powerlaw_sigma[a];
    const std::vector<double> x = signal::KasdinNoise(w, e.powerlaw_gamma[a]);
    for (size_t i = 0; i < n; ++i) (*incr)[i][a] += x[i];
  }
}

/// Quantization of the accumulated output (pulse counting: the residual carries over, so the
/// sum of the outputs never drifts from the sum of the inputs by more than half a quantum).
void Quantize(double quantum, std::vector<Eigen::Vector3d>* incr) {
  if (quantum <= 0.0) return;
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  for (auto& d : *incr) {
    const Eigen::Vector3d want = d + residual;
    const Eigen::Vector3d q = (want / quantum).array().round() * quantum;
    residual = want - q;
    d = q;
  }
}

}  // namespace

ImuSeries ApplyImuErrors(const ImuSeries& ideal, const ImuErrorModel& model, uint64_t seed,
                         const std::vector<VibrationWindow>& vibration) {
  ImuSeries out = ideal;
  const size_t n = ideal.size();
  if (n == 0) return out;
  std::vector<double> dt(n), t0(n), t1(n), vib(n);
  const double nominal = ideal.nominal_rate_hz > 0.0 ? 1.0 / ideal.nominal_rate_hz : 0.01;
  const GpsTime origin = ideal.samples[0].t;
  for (size_t i = 0; i < n; ++i) {
    dt[i] = i == 0 ? nominal : SecondsBetween(ideal.samples[i].t, ideal.samples[i - 1].t);
    t1[i] = SecondsBetween(ideal.samples[i].t, origin);
    t0[i] = t1[i] - dt[i];
    // The level over the sample's interval (t - dt, t], taken at its middle: the sample
    // tagged at the end of the engines-off static has no vibration in it.
    vib[i] = VibrationLevel(vibration, ideal.samples[i].t - SecondsToNs(0.5 * dt[i]));
  }
  std::vector<Eigen::Vector3d> g(n), a(n);
  for (size_t i = 0; i < n; ++i) {
    g[i] = ideal.samples[i].dtheta_b;
    a[i] = ideal.samples[i].dv_b;
  }
  ApplyTriad(model.gyro, &g, dt, t0, t1, vib, model.vibration_hz, seed, kGyroGm, kGyroWhite, kGyroPowerlaw, kVibPhase);
  ApplyTriad(model.accel, &a, dt, t0, t1, vib, model.vibration_hz, seed, kAccelGm, kAccelWhite, kAccelPowerlaw,
             kVibPhase + 100);
  // Aliased dither spikes on the gyros (present whenever the IMU runs).
  if (model.dither_amplitude > 0.0 && !model.dither_hz.empty()) {
    NormalRng rng(StreamSeed(seed, kDitherPhase));
    // One phase per frequency, shared by the three axes: each residual dither oscillates about
    // a fixed axis, so it produces no coning (rectified) drift (docs/simulator.md "Dither").
    for (double f : model.dither_hz) {
      const double p = kTwoPi * rng.Uniform();
      for (size_t i = 0; i < n; ++i) {
        const double d = SinIncrement(model.dither_amplitude, f, p, t0[i], t1[i]);
        for (int k = 0; k < 3; ++k) g[i][k] += d;
      }
    }
  }
  Quantize(model.gyro.quantum, &g);
  Quantize(model.accel.quantum, &a);
  for (size_t i = 0; i < n; ++i) {
    out.samples[i].dtheta_b = g[i];
    out.samples[i].dv_b = a[i];
  }
  return out;
}

}  // namespace dgpos::sim
