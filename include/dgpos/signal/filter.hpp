#pragma once
/// @file
/// Applying FIR / IIR filters to sampled series (docs/signal.md section 5): causal,
/// zero-phase forward–backward (scipy.signal.filtfilt with its default odd padding), and
/// linear-phase single pass whose L/2-sample delay the caller removes by shifting time tags.
/// Records with gaps are split into segments first (SegmentsBetweenGaps); never filter across.
#include <cstddef>
#include <utility>
#include <vector>

#include "dgpos/signal/fir_design.hpp"

namespace dgpos::signal {

/// Causal FIR, zero initial state: y[n] = sum_k h[k] x[n-k] (scipy.signal.lfilter(h, 1, x)).
std::vector<double> FirCausal(const std::vector<double>& h, const std::vector<double>& x);

/// Causal IIR (direct form II transposed) with initial state zi (size max(|a|,|b|)-1, or
/// empty for zero state), as scipy.signal.lfilter(b, a, x, zi=zi).
std::vector<double> LFilter(const Iir& f, const std::vector<double>& x, const std::vector<double>& zi = {});

/// Steady-state initial condition for a unit step (scipy.signal.lfilter_zi).
std::vector<double> LFilterZi(const Iir& f);

/// Zero-phase forward–backward filtering, scipy.signal.filtfilt(b, a, x) with padtype='odd'
/// and padlen = 3 * max(|a|, |b|) (or `padlen` when >= 0). Needs x.size() > padlen.
/// FIR filters (a = [1]) go through FFT convolution. Magnitude response |H|^2, no delay.
std::vector<double> FiltFilt(const Iir& f, const std::vector<double>& x, int padlen = -1);

/// Single-pass linear-phase FIR with the delay removed: y[n] = sum_k h[k] x[n + L/2 - k],
/// L = h.size() - 1 even, the record ends extended by odd reflection (2 x[0] - x[j]) so
/// that a straight line passes unchanged. Magnitude response |H|, exact linear phase.
std::vector<double> FirLinearPhase(const std::vector<double>& h, const std::vector<double>& x);

/// [begin, end) index ranges of a tag series between gaps: a new segment starts where the
/// interval exceeds `factor` times the nominal interval [ns].
std::vector<std::pair<size_t, size_t>> SegmentsBetweenGaps(const std::vector<int64_t>& t_ns, int64_t nominal_ns,
                                                           double factor = 1.5);

}  // namespace dgpos::signal
