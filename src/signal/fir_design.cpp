// FIR / IIR design (docs/signal.md sections 1-4). Own implementations; scipy is the oracle.
#include "dgpos/signal/fir_design.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Dense>

namespace dgpos::signal {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Sinc(double x) {
  if (x == 0.0) return 1.0;
  const double px = kPi * x;
  return std::sin(px) / px;
}

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

bool ParseWindow(const std::string& name, Window* w) {
  if (name == "rectangular" || name == "boxcar") *w = Window::kRectangular;
  else if (name == "bartlett") *w = Window::kBartlett;
  else if (name == "hann" || name == "hanning") *w = Window::kHann;
  else if (name == "hamming") *w = Window::kHamming;
  else if (name == "blackman") *w = Window::kBlackman;
  else if (name == "kaiser") *w = Window::kKaiser;
  else return false;
  return true;
}

std::vector<double> MakeWindow(Window w, int M, double beta) {
  Require(M >= 1, "window length must be >= 1");
  std::vector<double> out(M, 1.0);
  if (M == 1) return out;
  const double den = M - 1;
  for (int n = 0; n < M; ++n) {
    const double x = 2.0 * kPi * n / den;
    switch (w) {
      case Window::kRectangular: break;
      case Window::kBartlett: out[n] = (n <= den / 2) ? 2.0 * n / den : 2.0 - 2.0 * n / den; break;
      case Window::kHann: out[n] = 0.5 - 0.5 * std::cos(x); break;
      case Window::kHamming: out[n] = 0.54 - 0.46 * std::cos(x); break;
      case Window::kBlackman: out[n] = 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x); break;
      case Window::kKaiser: {
        const double alpha = den / 2.0, r = (n - alpha) / alpha;
        out[n] = std::cyl_bessel_i(0.0, beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / std::cyl_bessel_i(0.0, beta);
        break;
      }
    }
  }
  return out;
}

std::vector<double> FirWin(int numtaps, double cutoff_hz, double fs_hz, Window w, double beta, bool highpass) {
  Require(numtaps >= 1, "numtaps must be >= 1");
  Require(fs_hz > 0 && cutoff_hz > 0 && cutoff_hz < fs_hz / 2, "cutoff must lie in (0, fs/2)");
  Require(!highpass || numtaps % 2 == 1, "a high-pass FIR needs an odd number of taps");
  const double c = cutoff_hz / (fs_hz / 2);  // normalised to Nyquist as in scipy
  const double alpha = 0.5 * (numtaps - 1);
  const std::vector<double> win = MakeWindow(w, numtaps, beta);
  std::vector<double> h(numtaps);
  double s = 0.0;
  for (int n = 0; n < numtaps; ++n) {
    const double m = n - alpha;
    const double ideal = highpass ? Sinc(m) - c * Sinc(c * m) : c * Sinc(c * m);
    h[n] = ideal * win[n];
  }
  // Exact linear phase: mirror the first half (removes 1-ulp asymmetries of the formulas).
  for (int n = 0; n < numtaps / 2; ++n) h[numtaps - 1 - n] = h[n];
  for (int n = 0; n < numtaps; ++n) {
    // Unit gain at DC (low-pass) or at Nyquist (high-pass): cos(pi m f), f = 0 or 1.
    s += h[n] * (highpass ? std::cos(kPi * (n - alpha)) : 1.0);
  }
  for (double& v : h) v /= s;
  return h;
}

double KaiserBeta(double a_db) {
  if (a_db > 50.0) return 0.1102 * (a_db - 8.7);
  if (a_db > 21.0) return 0.5842 * std::pow(a_db - 21.0, 0.4) + 0.07886 * (a_db - 21.0);
  return 0.0;
}

KaiserSpec KaiserOrd(double ripple_db, double width_hz, double fs_hz) {
  const double a = std::abs(ripple_db);
  Require(a >= 8.0, "kaiserord: ripple attenuation must be >= 8 dB");
  Require(width_hz > 0 && fs_hz > 0, "kaiserord: width and rate must be positive");
  const double width = width_hz / (fs_hz / 2);
  KaiserSpec k;
  k.beta = KaiserBeta(a);
  k.numtaps = static_cast<int>(std::ceil((a - 7.95) / 2.285 / (kPi * width) + 1.0));
  return k;
}

// ---------------------------------------------------------------------------------------
// Parks–McClellan: weighted Chebyshev approximation of D(f) by A(f) = sum_k a_k cos(2 pi k f)
// (type I) on a dense grid, by the Remez multiple exchange (docs/signal.md section 3).
namespace {

struct Grid {
  std::vector<double> f, d, w;   // frequency (cycles/sample), desired, weight
  std::vector<int> band;         // band index of each point
};

// Dense grid: spacing 0.5 / (density * r); each band gets round((hi - lo) / delf) points
// starting at its lower edge, the last moved onto the upper edge (the grid scipy uses).
Grid MakeGrid(const std::vector<double>& edges, const std::vector<double>& desired, const std::vector<double>& weights,
              int r, int density) {
  Grid g;
  const double delf = 0.5 / (density * r);
  const int nb = static_cast<int>(edges.size() / 2);
  for (int b = 0; b < nb; ++b) {
    const double lo = edges[2 * b], hi = edges[2 * b + 1];
    const int k = std::max(1, static_cast<int>((hi - lo) / delf + 0.5));
    for (int i = 0; i < k; ++i) {
      g.f.push_back(i == k - 1 ? hi : lo + i * delf);
      g.d.push_back(desired[b]);
      g.w.push_back(weights[b]);
      g.band.push_back(b);
    }
  }
  return g;
}

// Barycentric weights of nodes x (scaled by 2 per factor to stay in range).
std::vector<double> BaryWeights(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<double> b(n, 1.0);
  for (size_t k = 0; k < n; ++k)
    for (size_t j = 0; j < n; ++j)
      if (j != k) b[k] /= 2.0 * (x[k] - x[j]);
  return b;
}

struct Interpolant {
  std::vector<double> x, y, b;
  double Eval(double xe) const {
    double num = 0, den = 0;
    for (size_t k = 0; k < x.size(); ++k) {
      const double dx = xe - x[k];
      if (dx == 0.0) return y[k];
      const double t = b[k] / dx;
      num += t * y[k];
      den += t;
    }
    return num / den;
  }
};

}  // namespace

std::vector<double> Remez(int numtaps, const std::vector<double>& bands_hz, const std::vector<double>& desired,
                          const std::vector<double>& weights_in, double fs_hz, const RemezOptions& opt) {
  Require(numtaps >= 3, "remez: numtaps must be >= 3");
  Require(bands_hz.size() >= 2 && bands_hz.size() % 2 == 0, "remez: bands must be pairs of edges");
  const size_t nb = bands_hz.size() / 2;
  Require(desired.size() == nb, "remez: one desired gain per band");
  std::vector<double> weights = weights_in.empty() ? std::vector<double>(nb, 1.0) : weights_in;
  Require(weights.size() == nb, "remez: one weight per band");
  std::vector<double> edges(bands_hz.size());
  for (size_t i = 0; i < edges.size(); ++i) {
    edges[i] = bands_hz[i] / fs_hz;
    Require(edges[i] >= 0 && edges[i] <= 0.5, "remez: band edges must lie in [0, fs/2]");
    Require(i == 0 || edges[i] >= edges[i - 1], "remez: band edges must ascend");
  }
  const bool odd = numtaps % 2 == 1;
  const int r = numtaps / 2 + (odd ? 1 : 0);  // number of cosine functions
  Grid g = MakeGrid(edges, desired, weights, r, opt.grid_density);
  if (!odd) {  // type II: A = cos(pi f) P(f); drop f = 1/2 where cos vanishes
    Grid h;
    for (size_t i = 0; i < g.f.size(); ++i) {
      const double c = std::cos(kPi * g.f[i]);
      if (c < 1e-12) continue;
      h.f.push_back(g.f[i]);
      h.d.push_back(g.d[i] / c);
      h.w.push_back(g.w[i] * c);
      h.band.push_back(g.band[i]);
    }
    g = h;
  }
  const int ng = static_cast<int>(g.f.size());
  Require(ng > r + 1, "remez: grid too small for the number of taps");
  std::vector<double> gx(ng);
  for (int i = 0; i < ng; ++i) gx[i] = std::cos(2.0 * kPi * g.f[i]);

  std::vector<int> ext(r + 1);
  for (int i = 0; i <= r; ++i) ext[i] = static_cast<int>(static_cast<long long>(i) * (ng - 1) / r);

  Interpolant A;
  std::vector<double> err(ng);
  bool converged = false;
  for (int iter = 0; iter < opt.max_iter; ++iter) {
    // Levelled error delta on the reference set.
    std::vector<double> xr(r + 1);
    for (int k = 0; k <= r; ++k) xr[k] = gx[ext[k]];
    const std::vector<double> ad = BaryWeights(xr);
    double num = 0, den = 0;
    for (int k = 0; k <= r; ++k) {
      num += ad[k] * g.d[ext[k]];
      den += ((k % 2) ? -1.0 : 1.0) * ad[k] / g.w[ext[k]];
    }
    const double delta = num / den;
    A.x.assign(xr.begin(), xr.end() - 1);
    A.y.resize(r);
    for (int k = 0; k < r; ++k) A.y[k] = g.d[ext[k]] - ((k % 2) ? -1.0 : 1.0) * delta / g.w[ext[k]];
    A.b = BaryWeights(A.x);
    double emax = 0;
    for (int i = 0; i < ng; ++i) {
      err[i] = g.w[i] * (g.d[i] - A.Eval(gx[i]));
      emax = std::max(emax, std::abs(err[i]));
    }
    const double ad_abs = std::abs(delta);
    if (emax <= ad_abs * (1.0 + 1e-12)) {
      converged = true;
      break;
    }
    // Candidates: local extrema of the signed error within each band, plus the old reference.
    std::vector<int> cand;
    std::vector<char> is_old(ng, 0);
    for (int k = 0; k <= r; ++k) is_old[ext[k]] = 1;
    for (int i = 0; i < ng; ++i) {
      const double e = err[i];
      if (e == 0.0 && !is_old[i]) continue;
      bool ext_ok = true;
      if (i > 0 && g.band[i - 1] == g.band[i]) ext_ok &= (e > 0 ? e >= err[i - 1] : e <= err[i - 1]);
      if (i + 1 < ng && g.band[i + 1] == g.band[i]) ext_ok &= (e > 0 ? e >= err[i + 1] : e <= err[i + 1]);
      if ((ext_ok && std::abs(e) >= ad_abs) || is_old[i]) cand.push_back(i);
    }
    // Merge runs of equal sign, keeping the largest |E|.
    std::vector<int> alt;
    for (int i : cand) {
      if (!alt.empty() && (err[alt.back()] > 0) == (err[i] > 0)) {
        if (std::abs(err[i]) > std::abs(err[alt.back()])) alt.back() = i;
      } else {
        alt.push_back(i);
      }
    }
    Require(static_cast<int>(alt.size()) >= r + 1, "remez: lost alternation (ill-posed specification)");
    while (static_cast<int>(alt.size()) > r + 1) {
      if (static_cast<int>(alt.size()) == r + 2) {
        if (std::abs(err[alt.front()]) < std::abs(err[alt.back()])) alt.erase(alt.begin());
        else alt.pop_back();
        continue;
      }
      size_t imin = 0;
      for (size_t j = 1; j < alt.size(); ++j)
        if (std::abs(err[alt[j]]) < std::abs(err[alt[imin]])) imin = j;
      alt.erase(alt.begin() + imin);
      if (imin > 0 && imin < alt.size()) {  // neighbours now share a sign: keep the larger
        if (std::abs(err[alt[imin - 1]]) < std::abs(err[alt[imin]])) alt.erase(alt.begin() + imin - 1);
        else alt.erase(alt.begin() + imin);
      }
    }
    if (alt == ext) {
      converged = true;
      break;
    }
    ext = alt;
  }
  Require(converged, "remez: no convergence (try more iterations or a wider transition band)");

  // Impulse response from samples of H(f) = exp(-j 2 pi f M) A(f) at f_k = k / N.
  const int N = numtaps;
  const double M = 0.5 * (N - 1);
  std::vector<double> Ak(N);
  for (int k = 0; k < N; ++k) {
    const double f = static_cast<double>(k) / N;
    double a = A.Eval(std::cos(2.0 * kPi * f));
    if (!odd) a *= std::cos(kPi * f);
    Ak[k] = a;
  }
  std::vector<double> h(N);
  for (int n = 0; n < N; ++n) {
    double s = 0;
    for (int k = 0; k < N; ++k) s += Ak[k] * std::cos(2.0 * kPi * k * (n - M) / N);
    h[n] = s / N;
  }
  for (int n = 0; n < N / 2; ++n) {  // exact symmetry
    const double v = 0.5 * (h[n] + h[N - 1 - n]);
    h[n] = h[N - 1 - n] = v;
  }
  return h;
}

std::vector<double> Firls(int numtaps, const std::vector<double>& bands_hz, const std::vector<double>& desired,
                          const std::vector<double>& weights_in, double fs_hz) {
  Require(numtaps >= 1 && numtaps % 2 == 1, "firls: numtaps must be odd");
  Require(bands_hz.size() >= 2 && bands_hz.size() % 2 == 0, "firls: bands must be pairs of edges");
  const size_t nb = bands_hz.size() / 2;
  Require(desired.size() == bands_hz.size(), "firls: one desired gain per band edge");
  std::vector<double> weights = weights_in.empty() ? std::vector<double>(nb, 1.0) : weights_in;
  Require(weights.size() == nb, "firls: one weight per band");
  const int M = (numtaps - 1) / 2;
  // Frequency u = f / (fs/2) in [0, 1]; A(u) = sum_k a_k cos(pi k u).
  auto I0 = [](int m, double u1, double u2) { return u2 * Sinc(m * u2) - u1 * Sinc(m * u1); };
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(M + 1, M + 1);
  Eigen::VectorXd bvec = Eigen::VectorXd::Zero(M + 1);
  for (size_t b = 0; b < nb; ++b) {
    const double u1 = bands_hz[2 * b] / (fs_hz / 2), u2 = bands_hz[2 * b + 1] / (fs_hz / 2);
    Require(u1 >= 0 && u2 <= 1 && u2 >= u1, "firls: band edges must ascend within [0, fs/2]");
    const double d1 = desired[2 * b], d2 = desired[2 * b + 1], wb = weights[b];
    const double s = u2 > u1 ? (d2 - d1) / (u2 - u1) : 0.0;
    for (int j = 0; j <= M; ++j) {
      for (int k = 0; k <= M; ++k) Q(j, k) += wb * 0.5 * (I0(j - k, u1, u2) + I0(j + k, u1, u2));
      double lin;
      if (j == 0) {
        lin = 0.5 * (u2 - u1) * (u2 - u1);
      } else {
        const double pk = kPi * j;
        lin = (u2 - u1) * std::sin(pk * u2) / pk + (std::cos(pk * u2) - std::cos(pk * u1)) / (pk * pk);
      }
      bvec(j) += wb * (d1 * I0(j, u1, u2) + s * lin);
    }
  }
  const Eigen::VectorXd a = Q.ldlt().solve(bvec);
  std::vector<double> h(numtaps);
  h[M] = a(0);
  for (int k = 1; k <= M; ++k) h[M - k] = h[M + k] = 0.5 * a(k);
  return h;
}

std::vector<double> LsThesis(int numtaps, double pass_hz, double stop_hz, double fs_hz, double pass_weight,
                             double stop_weight, int grid_points) {
  Require(numtaps >= 3, "ls: numtaps must be >= 3");
  Require(0 < pass_hz && pass_hz < stop_hz && stop_hz < fs_hz / 2, "ls: need 0 < pass < stop < fs/2");
  Require(pass_weight > 0 && stop_weight > 0 && grid_points >= 2 * numtaps, "ls: bad weights or grid");
  const double T = 1.0 / fs_hz, half_L = 0.5 * (numtaps - 1);
  const double width = pass_hz + (fs_hz / 2 - stop_hz);
  std::vector<double> f, c2, a;
  const int np = std::max(2, static_cast<int>(grid_points * pass_hz / width));
  const int ns = std::max(2, grid_points - np);
  for (int i = 0; i < np; ++i) {
    f.push_back(pass_hz * i / (np - 1));
    c2.push_back(pass_weight);
    a.push_back(1.0);
  }
  for (int i = 0; i < ns; ++i) {
    f.push_back(stop_hz + (fs_hz / 2 - stop_hz) * i / (ns - 1));
    c2.push_back(stop_weight);
    a.push_back(0.0);
  }
  std::vector<double> phi_xx(numtaps, 0.0);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(numtaps);
  for (size_t n = 0; n < f.size(); ++n) {
    const double w = 2.0 * kPi * f[n] * T, theta = -w * half_L;
    for (int k = 0; k < numtaps; ++k) {
      phi_xx[k] += c2[n] * std::cos(w * k);                 // eq. (3.9) first line
      p(k) += a[n] * c2[n] * std::cos(w * k + theta);       // eq. (3.9) second line
    }
  }
  Eigen::MatrixXd R(numtaps, numtaps);
  for (int j = 0; j < numtaps; ++j)
    for (int k = 0; k < numtaps; ++k) R(j, k) = phi_xx[std::abs(j - k)];
  const Eigen::VectorXd w = R.ldlt().solve(p);  // eq. (3.8)
  // The exact solution is symmetric (R persymmetric, p even about L/2); remove the rounding
  // asymmetry of the ill-conditioned solve.
  std::vector<double> h(numtaps);
  for (int k = 0; k < numtaps; ++k) h[k] = 0.5 * (w(k) + w(numtaps - 1 - k));
  double s = 0;
  for (double v : h) s += v;
  for (double& v : h) v /= s;
  return h;
}

std::vector<double> SpectralInvert(const std::vector<double>& h_lowpass) {
  Require(h_lowpass.size() % 2 == 1, "band interchange needs an odd number of taps");
  std::vector<double> h(h_lowpass.size());
  for (size_t i = 0; i < h.size(); ++i) h[i] = -h_lowpass[i];
  h[h.size() / 2] += 1.0;
  return h;
}

Iir Butterworth(int order, double cutoff_hz, double fs_hz, bool highpass) {
  using C = std::complex<double>;
  Require(order >= 1, "butter: order must be >= 1");
  Require(fs_hz > 0 && cutoff_hz > 0 && cutoff_hz < fs_hz / 2, "butter: cutoff must lie in (0, fs/2)");
  // Analogue prototype poles (unit cut-off), pre-warped cut-off with the internal fs = 2.
  const double wn = cutoff_hz / (fs_hz / 2);
  const double fs2 = 4.0;  // 2 * fs with fs = 2 (scipy's normalisation)
  const double warped = 2.0 * 2.0 * std::tan(kPi * wn / 2.0);
  std::vector<C> p(order);
  for (int i = 0; i < order; ++i) {
    const int m = -order + 1 + 2 * i;
    p[i] = -std::exp(C(0.0, kPi * m / (2.0 * order)));
  }
  std::vector<C> z;  // analogue zeros
  double k = 1.0;
  if (!highpass) {
    for (C& pi : p) pi *= warped;
    k = std::pow(warped, order);
  } else {
    C prod_neg_p(1.0, 0.0);
    for (C& pi : p) {
      prod_neg_p *= -pi;
      pi = warped / pi;
    }
    z.assign(order, C(0.0, 0.0));
    k = (C(1.0, 0.0) / prod_neg_p).real();
  }
  // Bilinear transform.
  C num(1.0, 0.0), den(1.0, 0.0);
  std::vector<C> zd, pd;
  for (const C& zi : z) {
    num *= fs2 - zi;
    zd.push_back((fs2 + zi) / (fs2 - zi));
  }
  for (const C& pi : p) {
    den *= fs2 - pi;
    pd.push_back((fs2 + pi) / (fs2 - pi));
  }
  while (zd.size() < pd.size()) zd.push_back(C(-1.0, 0.0));
  const double kd = k * (num / den).real();
  auto poly = [](const std::vector<C>& roots) {
    std::vector<C> c{C(1.0, 0.0)};
    for (const C& r : roots) {
      std::vector<C> n(c.size() + 1, C(0.0, 0.0));
      for (size_t i = 0; i < c.size(); ++i) {
        n[i] += c[i];
        n[i + 1] -= r * c[i];
      }
      c = n;
    }
    std::vector<double> out(c.size());
    for (size_t i = 0; i < c.size(); ++i) out[i] = c[i].real();
    return out;
  };
  Iir f;
  f.b = poly(zd);
  for (double& v : f.b) v *= kd;
  f.a = poly(pd);
  return f;
}

double FirGain(const std::vector<double>& h, double f_hz, double fs_hz) {
  const double w = 2.0 * kPi * f_hz / fs_hz;
  double re = 0, im = 0;
  for (size_t n = 0; n < h.size(); ++n) {
    re += h[n] * std::cos(w * n);
    im -= h[n] * std::sin(w * n);
  }
  return std::hypot(re, im);
}

double IirGain(const Iir& f, double f_hz, double fs_hz) {
  const double w = 2.0 * kPi * f_hz / fs_hz;
  std::complex<double> nb(0, 0), na(0, 0);
  for (size_t n = 0; n < f.b.size(); ++n) nb += f.b[n] * std::exp(std::complex<double>(0, -w * n));
  for (size_t n = 0; n < f.a.size(); ++n) na += f.a[n] * std::exp(std::complex<double>(0, -w * n));
  return std::abs(nb / na);
}

}  // namespace dgpos::signal
