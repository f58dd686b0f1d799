#pragma once
/// @file
/// Power-law (1/f^α) noise by Kasdin's method (N. J. Kasdin, "Discrete simulation of colored
/// noise and stochastic processes and 1/f^α power law noise generation", Proc. IEEE 83(5),
/// 1995, eq. 116): white noise filtered by the fractional-difference filter
/// h_0 = 1, h_k = h_{k-1} (k - 1 + α/2) / k, whose PSD is σ² |2 sin(π f Δt)|^{-α} ∝ 1/f^α
/// at low frequency. α = 0 white, α = 2 random walk, α = -2 first difference of white noise
/// (thesis γ ≈ -2), α = 0.5 the thesis' faulty y-gyro. Convolution by FFT (FFTW, estimate
/// plans: deterministic). docs/simulator.md "Kasdin generator".
#include <cstddef>
#include <vector>

namespace dgpos::sim {

/// The first n filter coefficients h_k for exponent alpha.
std::vector<double> KasdinFilter(double alpha, std::size_t n);

/// Filter white noise `w` (any scale) with the Kasdin filter truncated at w.size() taps:
/// x_n = sum_{k=0}^{n} h_k w_{n-k}. Exact linear convolution (zero-padded FFT).
std::vector<double> KasdinNoise(double alpha, const std::vector<double>& w);

}  // namespace dgpos::sim
