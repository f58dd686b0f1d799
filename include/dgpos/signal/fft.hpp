#pragma once
/// @file
/// Real FFTs through FFTW3 (FFTW_ESTIMATE plans, serialised plan creation) and FFT
/// convolution. Conventions as numpy.fft.rfft / irfft (unnormalised forward, 1/n inverse).
#include <complex>
#include <vector>

namespace dgpos::signal {

/// Forward real FFT of x: n/2 + 1 bins, X_k = sum_n x_n exp(-2 pi i k n / N).
std::vector<std::complex<double>> Rfft(const std::vector<double>& x);
/// Inverse of Rfft for a length-n signal (divides by n).
std::vector<double> Irfft(const std::vector<std::complex<double>>& X, size_t n);
/// Smallest m >= n of the form 2^a 3^b 5^c (fast FFTW sizes).
size_t NiceFftSize(size_t n);
/// Full linear convolution (length x.size() + h.size() - 1): direct for filters of <= 48
/// taps, else FFT overlap-add with blocks of a power of two >= 8 taps (rounding error
/// ~1e-15 relative to sum |h| max |x|).
std::vector<double> Convolve(const std::vector<double>& x, const std::vector<double>& h);

}  // namespace dgpos::signal
