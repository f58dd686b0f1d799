#pragma once
/// @file
/// RINEX observation (2.10/2.11, 3.02-3.05, mixed) and navigation (2 GPS/GLONASS, 3 mixed)
/// readers, and a RINEX 3.04 observation writer. Types are in dgpos/gnss. Every error names
/// the file, the 1-based line and the field (docs/formats.md "RINEX").
#include <string>
#include <string_view>
#include "dgpos/core/error.hpp"
#include "dgpos/gnss/ephemeris.hpp"
#include "dgpos/gnss/observation.hpp"

namespace dgpos::io {

/// Read a RINEX observation file. Epochs with flags 2-5 (events, header records) are skipped
/// (their special records consumed); flag 6 (cycle slip records) is skipped too. Time going
/// backwards or duplicated epochs are an error (reported, not patched).
Result<gnss::ObsData> ReadRinexObs(const std::string& path);
/// Same from a buffer; `name` is used in error messages.
Result<gnss::ObsData> ParseRinexObs(std::string_view text, const std::string& name);

/// Read a RINEX navigation file (GPS 'N', GLONASS 'G', mixed 3.x: G/E/J/C Keplerian, R).
Result<gnss::NavData> ReadRinexNav(const std::string& path);
Result<gnss::NavData> ParseRinexNav(std::string_view text, const std::string& name);
/// Merge several navigation files (ephemerides appended; first valid Klobuchar kept).
void MergeNav(const gnss::NavData& extra, gnss::NavData* into);

/// Write a RINEX 3.04 observation file through AtomicFile. The header's `codes` decide the
/// columns; `values` of each SatObservation are written in that order (F14.3, LLI, SSI).
Result<bool> WriteRinex3Obs(const std::string& path, const gnss::ObsData& data,
                            const std::string& program = "dgpos");
/// Same to a string.
std::string FormatRinex3Obs(const gnss::ObsData& data, const std::string& program = "dgpos");

}  // namespace dgpos::io
