#pragma once
/// @file
/// 1/f^gamma noise generator of Kasdin (1995, Proc. IEEE 83(5), eq. 116): white Gaussian
/// noise filtered by the fractional-integration filter h_0 = 1, h_k = h_{k-1} (k - 1 + g/2) / k,
/// giving a one-sided PSD S(f) = Q / |2 sin(pi f T)|^gamma ~ Q / (2 pi f T)^gamma. The thesis
/// uses it as the reference independent of wavelet synthesis (thesis 4.4.2), and the simulator
/// for the IMU's 1/f^gamma error term (docs/simulator.md "Kasdin generator"). gamma = 0 white,
/// 2 random walk, -2 first difference of white noise (thesis gamma ~ -2), 0.5 the thesis'
/// faulty y-gyro.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dgpos::signal {

/// n samples of 1/f^gamma noise; gamma in [-2, 2] (any real works), `q` the variance of the
/// driving white noise, deterministic for a given `seed` (std::mt19937_64 + normal_distribution).
std::vector<double> KasdinNoise(size_t n, double gamma, double q, uint64_t seed);

/// Colour given white noise `w` (any scale) with the Kasdin filter truncated at w.size() taps:
/// x_n = sum_{k=0}^{n} h_k w_{n-k}, an exact linear convolution (signal::Convolve: direct
/// when the filter ends in zeros after <= 48 taps, as for integer gamma <= 0, else by FFT).
/// Callers with their own random streams (the simulator) draw `w` themselves.
std::vector<double> KasdinNoise(const std::vector<double>& w, double gamma);

/// The Kasdin filter coefficients h_0..h_{n-1}.
std::vector<double> KasdinFilter(size_t n, double gamma);

}  // namespace dgpos::signal
