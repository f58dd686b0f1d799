#include "dgpos/wavelet/noise_model.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace dgpos::wavelet {

double NoiseModel::VarianceAtOctave(int octave) const {
  const int m = levels + 1 - octave;
  return sigma2 * std::exp2(-gamma * m) + sigma_w2;
}

bool EmOptions::Validate(std::string* why) const {
  if (max_iter < 1) return *why = "em.max_iter must be >= 1", false;
  if (!(tol > 0)) return *why = "em.tol must be > 0", false;
  return true;
}

bool MovingOptions::Validate(std::string* why) const {
  if (window < 64) return *why = "window must be >= 64 samples", false;
  if (step < 1) return *why = "step must be >= 1", false;
  if (levels < 0) return *why = "levels must be >= 0 (0 = automatic)", false;
  if (!(min_band_hz >= 0)) return *why = "highpass frequency must be >= 0", false;
  return em.Validate(why);
}

NoiseModel EstimateNoiseEm(const std::vector<double>& var, const std::vector<double>& count, int first_m, int levels,
                           const EmOptions& opt) {
  const size_t M = var.size();
  if (M < 3 || count.size() != M) throw std::invalid_argument("noise EM: needs >= 3 bands");
  std::vector<double> m(M);
  double sumN = 0, sumMN = 0;
  for (size_t i = 0; i < M; ++i) {
    m[i] = first_m + static_cast<double>(i);
    if (!(var[i] > 0) || !(count[i] > 0)) throw std::invalid_argument("noise EM: every band needs a positive variance");
    sumN += count[i];
    sumMN += m[i] * count[i];
  }
  std::vector<double> C(M);
  for (size_t i = 0; i < M; ++i) C[i] = m[i] / sumMN - 1.0 / sumN;
  // Start: the best point of a coarse grid over gamma and the white share of the smallest
  // band variance (sigma2 then from the remaining variances), judged by eq. (4.13). EM is
  // slow near a vanishing component, so a start close to the optimum matters.
  auto loglik0 = [&](double gam, double s2, double w2) {
    double l = 0;
    for (size_t i = 0; i < M; ++i) {
      const double v = s2 * std::exp2(-gam * m[i]) + w2;
      l -= 0.5 * count[i] * (var[i] / v + std::log(v));
    }
    return l;
  };
  const double vmin = *std::min_element(var.begin(), var.end());
  NoiseModel r;
  r.levels = levels;
  double best = -std::numeric_limits<double>::infinity();
  for (double gam = -4.0; gam <= 4.0 + 1e-9; gam += 0.25) {
    for (double frac : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98}) {
      const double w2 = frac * vmin;
      double s2 = 0;
      for (size_t i = 0; i < M; ++i) s2 += count[i] * std::max(var[i] - w2, 1e-3 * var[i]) * std::exp2(gam * m[i]);
      s2 /= sumN;
      const double l = loglik0(gam, s2, w2);
      if (l > best) {
        best = l;
        r.gamma = gam;
        r.sigma2 = s2;
        r.sigma_w2 = w2;
      }
    }
  }
  struct Theta {
    double gamma, sigma2, sigma_w2;
  };
  std::vector<double> Sx(M), Sw(M), c(M);
  // One EM step (Appendix A): E step, then the M step.
  auto em_step = [&](const Theta& t) {
    for (size_t i = 0; i < M; ++i) {
      const double s = t.sigma2 * std::exp2(-t.gamma * m[i]);
      const double tot = t.sigma_w2 + s;
      const double A = t.sigma_w2 * s / tot;
      const double bw = t.sigma_w2 / tot, bx = s / tot;
      Sw[i] = A + bw * bw * var[i];
      Sx[i] = A + bx * bx * var[i];
      c[i] = C[i] * count[i] * Sx[i];
    }
    // gamma: root of g(gamma) = sum c_m 2^(gamma m); c changes sign once, so the root is unique.
    auto g = [&](double gam, double* dg) {
      double v = 0, d = 0;
      for (size_t i = 0; i < M; ++i) {
        const double e = c[i] * std::exp2(gam * (m[i] - m[M - 1]));  // scaled by 2^(-gamma m_max)
        v += e;
        d += e * (m[i] - m[M - 1]) * std::log(2.0);
      }
      *dg = d;
      return v;
    };
    double lo = t.gamma - 1, hi = t.gamma + 1, dg;
    double glo = g(lo, &dg), ghi = g(hi, &dg);
    for (int k = 0; k < 60 && glo > 0; ++k) glo = g(lo -= 2.0 * (k + 1), &dg);
    for (int k = 0; k < 60 && ghi < 0; ++k) ghi = g(hi += 2.0 * (k + 1), &dg);
    double gam = std::clamp(t.gamma, lo, hi);
    for (int k = 0; k < 100; ++k) {  // safeguarded Newton
      const double v = g(gam, &dg);
      if (v < 0) lo = gam;
      else hi = gam;
      double next = (dg != 0) ? gam - v / dg : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const bool done = std::abs(next - gam) < 1e-13 || hi - lo < 1e-13;
      gam = next;
      if (done) break;
    }
    double s2 = 0, w2 = 0;
    for (size_t i = 0; i < M; ++i) {
      s2 += count[i] * Sx[i] * std::exp2(gam * m[i]);
      w2 += count[i] * Sw[i];
    }
    return Theta{gam, s2 / sumN, w2 / sumN};
  };
  // Log-likelihood (eq. 4.13) without constants.
  auto loglik = [&](const Theta& t) {
    double l = 0;
    for (size_t i = 0; i < M; ++i) {
      const double v = t.sigma2 * std::exp2(-t.gamma * m[i]) + t.sigma_w2;
      l -= 0.5 * count[i] * (var[i] / v + std::log(v));
    }
    return l;
  };
  // SQUAREM acceleration of the EM fixed-point map (Varadhan & Roland 2008) in
  // (gamma, ln sigma2, ln sigma_w2), with a likelihood safeguard: same fixed point (the ML
  // estimate), far fewer iterations when the white part is weakly observable.
  auto to_v = [](const Theta& t) { return std::array<double, 3>{t.gamma, std::log(t.sigma2), std::log(t.sigma_w2)}; };
  auto from_v = [](const std::array<double, 3>& v) {
    return Theta{std::clamp(v[0], -20.0, 20.0), std::exp(std::clamp(v[1], -700.0, 700.0)),
                 std::exp(std::clamp(v[2], -700.0, 700.0))};
  };
  // Pure 1/f^gamma (sigma_w2 = 0): one M step is the exact ML estimate.
  const Theta pure = em_step(Theta{r.gamma, r.sigma2, 0.0});
  NoiseModel rp = r;
  rp.gamma = pure.gamma;
  rp.sigma2 = pure.sigma2;
  rp.sigma_w2 = 0.0;
  rp.iterations = 1;
  rp.converged = true;
  rp.white_fitted = false;
  if (!opt.fit_white) return rp;
  const double ll_pure = loglik(Theta{pure.gamma, pure.sigma2, 0.0});
  Theta th{r.gamma, r.sigma2, r.sigma_w2};
  double ll = loglik(th);
  int cycles = 0;
  // Phase 1: accelerated EM cycles until the step is small (or a few dozen cycles).
  for (; cycles < std::min(opt.max_iter, 40); ++cycles) {
    const Theta t1 = em_step(th), t2 = em_step(t1);
    const auto v0 = to_v(th), v1 = to_v(t1), v2 = to_v(t2);
    double rr = 0, vv = 0;
    std::array<double, 3> rd{}, vd{};
    for (int k = 0; k < 3; ++k) {
      rd[k] = v1[k] - v0[k];
      vd[k] = v2[k] - 2 * v1[k] + v0[k];
      rr += rd[k] * rd[k];
      vv += vd[k] * vd[k];
    }
    Theta next = t2;
    if (vv > 0 && std::isfinite(vv)) {
      const double alpha = std::min(-1.0, -std::sqrt(rr / vv));
      std::array<double, 3> va{};
      for (int k = 0; k < 3; ++k) va[k] = v0[k] - 2 * alpha * rd[k] + alpha * alpha * vd[k];
      const Theta acc = em_step(from_v(va));
      if (std::isfinite(acc.gamma) && std::isfinite(acc.sigma2) && std::isfinite(acc.sigma_w2) && acc.sigma2 > 0 &&
          acc.sigma_w2 > 0 && loglik(acc) >= loglik(t2))
        next = acc;
    }
    const double step = std::abs(next.gamma - th.gamma);
    th = next;
    ll = loglik(th);
    if (step < opt.tol) break;
  }
  // Phase 2: Fisher scoring on eq. (4.13) in (gamma, ln sigma2, ln sigma_w2) with
  // backtracking. EM crawls along the flat gamma / sigma_w2 ridge; scoring reaches the same
  // ML point (a fixed point of the EM map, checked below) in a few steps.
  for (int it = 0; it < 200; ++it) {
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < M; ++i) {
      const double sx = th.sigma2 * std::exp2(-th.gamma * m[i]);
      const double v = sx + th.sigma_w2;
      const Eigen::Vector3d dv(-m[i] * std::log(2.0) * sx, sx, th.sigma_w2);
      grad += 0.5 * count[i] * (var[i] - v) / (v * v) * dv;
      info += 0.5 * count[i] / (v * v) * dv * dv.transpose();
    }
    const Eigen::Vector3d d = info.ldlt().solve(grad);
    if (!d.allFinite()) break;
    const auto v0 = to_v(th);
    double lam = 1.0;
    Theta cand = th;
    bool improved = false;
    for (int b = 0; b < 40; ++b, lam *= 0.5) {
      cand = from_v({v0[0] + lam * d(0), v0[1] + lam * d(1), v0[2] + lam * d(2)});
      if (loglik(cand) >= ll) {
        improved = true;
        break;
      }
    }
    if (!improved) break;
    const double step = lam * d.cwiseAbs().maxCoeff();
    th = cand;
    ll = loglik(th);
    r.iterations = cycles + it + 1;
    if (step < opt.tol * 1e-2) break;
  }
  {  // ML point = EM fixed point: one more EM step must not move it.
    const Theta t1 = em_step(th);
    r.converged = std::abs(t1.gamma - th.gamma) < opt.tol && std::abs(t1.sigma2 - th.sigma2) < opt.tol * th.sigma2 &&
                  std::abs(t1.sigma_w2 - th.sigma_w2) < opt.tol * th.sigma_w2;
  }
  r.gamma = th.gamma;
  r.sigma2 = th.sigma2;
  r.sigma_w2 = th.sigma_w2;
  r.white_fitted = true;
  // Likelihood-ratio choice between the nested models: the white floor is kept only when it
  // raises the log-likelihood by more than opt.white_lrt (else gamma is unidentifiable for a
  // white process and the pure model is the better estimate).
  if (ll - ll_pure < opt.white_lrt) return rp;
  return r;
}

NoiseModel EstimateNoise(const std::vector<double>& x, const FilterBank& w, int levels, double fs_hz,
                         double min_band_hz, const EmOptions& opt, double max_band_hz) {
  const double f_max = max_band_hz > 0 ? max_band_hz : fs_hz / 2;
  const Decomposition d = Wavedec(x, w, Boundary::kPeriodization, levels);
  std::vector<double> var, cnt;
  int first_m = 0;
  for (int m = 1; m <= levels; ++m) {
    const int octave = levels + 1 - m;
    const double f_lo = fs_hz / std::exp2(octave + 1);
    if (f_lo < min_band_hz * (1 - 1e-12) || 2 * f_lo > f_max * (1 + 1e-12)) continue;
    if (first_m == 0) first_m = m;
    const std::vector<double>& b = d.detail[m - 1];
    double s = 0;
    for (double v : b) s += v * v;
    var.push_back(s / static_cast<double>(b.size()));
    cnt.push_back(static_cast<double>(b.size()));
  }
  if (var.size() < 3)
    throw std::invalid_argument("noise estimation needs >= 3 wavelet bands above the high-pass frequency");
  return EstimateNoiseEm(var, cnt, first_m, levels, opt);
}

std::vector<WindowEstimate> EstimateNoiseMoving(const std::vector<double>& x, const FilterBank& w, double fs_hz,
                                                const MovingOptions& opt) {
  std::vector<WindowEstimate> out;
  const size_t win = std::min(x.size(), static_cast<size_t>(opt.window));
  if (win < 64) return out;
  const int levels = opt.levels > 0 ? opt.levels : std::max(3, static_cast<int>(std::floor(std::log2(win))) - 4);
  for (size_t s = 0; s + win <= x.size(); s += static_cast<size_t>(opt.step)) {
    std::vector<double> seg(x.begin() + s, x.begin() + s + win);
    out.push_back({s, EstimateNoise(seg, w, levels, fs_hz, opt.min_band_hz, opt.em, opt.skip_finest ? fs_hz / 4 : 0.0)});
  }
  return out;
}

}  // namespace dgpos::wavelet
