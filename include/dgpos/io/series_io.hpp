#pragma once
/// @file
/// Plain numeric series files (docs/signal.md "Files"): one value per line ('#' comment and
/// blank lines skipped), and CSV writers for FIR taps, spectra and noise parameters. All
/// writers are atomic (PATH.partial then rename).
#include <string>
#include <vector>

#include "dgpos/core/error.hpp"

namespace dgpos::io {

/// One finite number per line. Errors name FILE:LINE and field 'value'.
Result<std::vector<double>> ReadSeries(const std::string& path);
/// One value per line, shortest representation that reads back bit-identical.
Result<bool> WriteSeries(const std::string& path, const std::vector<double>& values);

/// CSV with a header line; columns of equal length (DGPOS_CHECK), values as %.17g.
Result<bool> WriteColumnsCsv(const std::string& path, const std::vector<std::string>& header,
                             const std::vector<std::vector<double>>& columns);

/// One row of a noise-parameter table (`dgpos noise`): window start time [s from the first
/// sample] and the model (gamma, sigma2, sigma_w2) in the series' units squared.
struct NoiseParamRow {
  double t_s, gamma, sigma2, sigma_w2;
};
/// Columns t_s,gamma,sigma2,sigma_w2.
Result<bool> WriteNoiseParamsCsv(const std::string& path, const std::vector<NoiseParamRow>& rows);

}  // namespace dgpos::io
