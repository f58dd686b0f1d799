#pragma once
/// @file
/// `dgpos inspect`: what a file is — type, time span, sample rate, gaps, duplicates; for
/// RINEX the epochs, interval, satellites and signals.
#include <string>

#include "dgpos/core/error.hpp"

namespace dgpos::io {

/// Guess a file's format from its first bytes/lines: "binary-imu", "rinex", "rtklib",
/// "trajectory", "kfgins-imu", "kfgins-gnss" (7 numeric columns: told apart by magnitudes;
/// pass the format explicitly when in doubt). Error when unreadable or unrecognised.
Result<std::string> DetectFormat(const std::string& path);

/// A human-readable report (several lines). `format` "" = detect. Errors (bad data, truncated
/// file) come back as Error with FILE:LINE.
Result<std::string> Inspect(const std::string& path, const std::string& format);

/// RINEX part of Inspect (src/io/inspect_rinex.cpp).
Result<std::string> InspectRinex(const std::string& path);

}  // namespace dgpos::io
