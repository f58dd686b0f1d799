#include "dgpos/wavelet/noise_model.hpp"

#include <algorithm>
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
  // Start: line fitted to log2 variances (weighted by N), split between the two parts.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < M; ++i) {
    const double w = count[i], y = std::log2(var[i]);
    sw += w;
    sx += w * m[i];
    sy += w * y;
    sxx += w * m[i] * m[i];
    sxy += w * m[i] * y;
  }
  const double slope = (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
  const double icpt = (sy - slope * sx) / sw;
  double vmin = *std::min_element(var.begin(), var.end());
  NoiseModel r;
  r.levels = levels;
  r.gamma = std::clamp(-slope, -10.0, 10.0);
  r.sigma2 = 0.9 * std::exp2(icpt);
  r.sigma_w2 = 0.1 * vmin;
  std::vector<double> Sx(M), Sw(M), c(M);
  for (int it = 1; it <= opt.max_iter; ++it) {
    // E step (Appendix A).
    for (size_t i = 0; i < M; ++i) {
      const double s = r.sigma2 * std::exp2(-r.gamma * m[i]);
      const double tot = r.sigma_w2 + s;
      const double A = r.sigma_w2 * s / tot;
      const double bw = r.sigma_w2 / tot, bx = s / tot;
      Sw[i] = A + bw * bw * var[i];
      Sx[i] = A + bx * bx * var[i];
      c[i] = C[i] * count[i] * Sx[i];
    }
    // M step: root of g(gamma) = sum c_m 2^(gamma m) (one sign change in c: unique root).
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
    double lo = r.gamma - 1, hi = r.gamma + 1, dg;
    double glo = g(lo, &dg), ghi = g(hi, &dg);
    for (int k = 0; k < 60 && glo > 0; ++k) glo = g(lo -= 2.0 * (k + 1), &dg);
    for (int k = 0; k < 60 && ghi < 0; ++k) ghi = g(hi += 2.0 * (k + 1), &dg);
    double gam = std::clamp(r.gamma, lo, hi);
    for (int k = 0; k < 100; ++k) {
      const double v = g(gam, &dg);
      if (v < 0) lo = gam;
      else hi = gam;
      double next = (dg != 0) ? gam - v / dg : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - gam) < 1e-13 || hi - lo < 1e-13) {
        gam = next;
        break;
      }
      gam = next;
    }
    double s2 = 0, w2 = 0;
    for (size_t i = 0; i < M; ++i) {
      s2 += count[i] * Sx[i] * std::exp2(gam * m[i]);
      w2 += count[i] * Sw[i];
    }
    const double dgam = std::abs(gam - r.gamma);
    r.gamma = gam;
    r.sigma2 = s2 / sumN;
    r.sigma_w2 = w2 / sumN;
    r.iterations = it;
    if (dgam < opt.tol) {
      r.converged = true;
      break;
    }
  }
  return r;
}

NoiseModel EstimateNoise(const std::vector<double>& x, const FilterBank& w, int levels, double fs_hz,
                         double min_band_hz, const EmOptions& opt) {
  const Decomposition d = Wavedec(x, w, Boundary::kPeriodization, levels);
  std::vector<double> var, cnt;
  int first_m = 0;
  for (int m = 1; m <= levels; ++m) {
    const int octave = levels + 1 - m;
    const double f_lo = fs_hz / std::exp2(octave + 1);
    if (f_lo < min_band_hz * (1 - 1e-12)) continue;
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
    out.push_back({s, EstimateNoise(seg, w, levels, fs_hz, opt.min_band_hz, opt.em)});
  }
  return out;
}

}  // namespace dgpos::wavelet
