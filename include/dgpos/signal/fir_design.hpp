#pragma once
/// @file
/// FIR and IIR low/high-pass design in double precision (thesis ch. 3.2, docs/signal.md).
/// Frequencies are in Hz with the sampling rate `fs_hz` given explicitly; a filter of
/// `numtaps` coefficients has order L = numtaps - 1 and (being symmetric) a group delay of
/// L/2 samples. Every design is checked against python3-scipy in src/signal/*_test.cpp.
#include <string>
#include <vector>

namespace dgpos::signal {

/// Window families of scipy.signal.get_window(name, M, fftbins=False) (symmetric windows).
enum class Window { kRectangular, kBartlett, kHann, kHamming, kBlackman, kKaiser };

/// Parse "rectangular"|"boxcar"|"bartlett"|"hann"|"hanning"|"hamming"|"blackman"|"kaiser";
/// false when unknown.
bool ParseWindow(const std::string& name, Window* w);

/// Symmetric window of length M (thesis eq. 3.7 for Kaiser with shape `beta`), exactly
/// scipy.signal.get_window(..., fftbins=False); agrees with it to 1e-15.
std::vector<double> MakeWindow(Window w, int M, double beta = 0.0);

/// Windowed-sinc FIR (scipy.signal.firwin, scale=True): low-pass with unit gain at DC, or
/// high-pass (the pass and stop bands interchanged, unit gain at Nyquist; numtaps must be odd).
/// `cutoff_hz` in (0, fs/2). Agrees with scipy to 1e-14.
std::vector<double> FirWin(int numtaps, double cutoff_hz, double fs_hz, Window w, double beta = 0.0,
                           bool highpass = false);

/// Kaiser design from a spec (scipy.signal.kaiserord): `ripple_db` the pass/stop deviation
/// in dB (positive), `width_hz` the transition width. Returns numtaps and beta.
struct KaiserSpec {
  int numtaps = 0;
  double beta = 0.0;
};
KaiserSpec KaiserOrd(double ripple_db, double width_hz, double fs_hz);
/// Kaiser beta for an attenuation `a_db` (scipy.signal.kaiser_beta, Kaiser 1974).
double KaiserBeta(double a_db);

/// Options of the Parks–McClellan (Remez exchange) design.
struct RemezOptions {
  int grid_density = 16;  ///< dense-grid points per extremal frequency (scipy default)
  int max_iter = 40;      ///< exchange iterations (scipy gives up after 25)
};

/// Parks–McClellan equiripple linear-phase FIR (type I/II, "bandpass" as scipy.signal.remez):
/// `bands_hz` pairs of edges in [0, fs/2] ascending, `desired` one gain per band, `weights`
/// one per band (empty = all 1). Own Remez exchange on scipy's dense grid (docs/signal.md
/// section 2), iterated to the discrete minimax optimum; measured <= 2.2e-14 from scipy on
/// six designs incl. type II and a band-pass. Throws std::invalid_argument on bad specs or
/// no convergence.
std::vector<double> Remez(int numtaps, const std::vector<double>& bands_hz, const std::vector<double>& desired,
                          const std::vector<double>& weights, double fs_hz, const RemezOptions& opt = {});

/// Weighted least-squares linear-phase FIR (scipy.signal.firls): minimises
/// sum_bands w_b * integral over the band of (A(f) - D(f))^2 df, D linear between
/// `desired[2b]` and `desired[2b+1]`. numtaps odd. Agrees with scipy to 1e-13.
std::vector<double> Firls(int numtaps, const std::vector<double>& bands_hz, const std::vector<double>& desired,
                          const std::vector<double>& weights, double fs_hz);

/// The thesis' eq. (3.8)–(3.9) least-squares design: w = R^-1 p with
/// R_jk = Phi_xx((j-k)T) = sum_n c_n^2 cos(2 pi f_n (j-k) T) and
/// p_j = Phi_dx(jT) = sum_n a_n c_n^2 cos(2 pi f_n j T + theta_n) over a grid f_n of
/// `grid_points` frequencies in [0, pass] and [stop, fs/2], a_n = 1 / 0 (pass / stop; the
/// thesis prints a_n^2, identical for 0/1 gains), theta_n = -2 pi f_n (L/2) T (linear phase),
/// c_n^2 = pass_weight / stop_weight. Unit DC gain after normalisation.
std::vector<double> LsThesis(int numtaps, double pass_hz, double stop_hz, double fs_hz, double pass_weight,
                             double stop_weight, int grid_points = 2048);

/// Reverse the roles of pass and stop band of a symmetric odd-length low-pass h (delta - h):
/// the high-pass "by interchanging the bands" used before noise estimation (thesis 4.4).
std::vector<double> SpectralInvert(const std::vector<double>& h_lowpass);

/// IIR transfer function b(z)/a(z), a[0] = 1.
struct Iir {
  std::vector<double> b, a;
};
/// Digital Butterworth of order `order` (scipy.signal.butter(order, fc, btype, fs=fs)):
/// bilinear transform with pre-warping; agrees with scipy to 1e-12 relative.
Iir Butterworth(int order, double cutoff_hz, double fs_hz, bool highpass = false);

/// |H(f)| of an FIR `h` at frequency f [Hz] (direct sum, exact).
double FirGain(const std::vector<double>& h, double f_hz, double fs_hz);
/// |H(f)| of an IIR.
double IirGain(const Iir& f, double f_hz, double fs_hz);

}  // namespace dgpos::signal
