#pragma once
/// @file
/// `--imu-format` and `--imu-csv` for the subcommands that read an IMU file (mechanize, align,
/// prefilter, integrate): the generic CSV column map comes from a YAML file or an inline
/// YAML mapping with the keys of docs/formats.md "Generic delimited text".
#include <CLI/CLI.hpp>
#include <string>

#include "dgpos/core/error.hpp"
#include "dgpos/io/imu_io.hpp"

namespace dgpos::cli {

inline constexpr const char* kImuFormatHelp = "kfgins|binary|csv (csv: column map from --imu-csv)";
inline constexpr const char* kImuCsvHelp =
    "Column map of a csv IMU file: a YAML file or an inline mapping, e.g. "
    "'{time_col: 0, gyro_cols: [1, 2, 3], accel_cols: [4, 5, 6], gyro_unit: deg/s, accel_unit: g, axes: RFU}' "
    "(docs/formats.md)";

/// Checks --imu-format / --imu-csv and puts the column map into `ro`. Returns "" when fine,
/// else the usage error text; a bad column map throws DataError naming FILE:LINE:key.
inline std::string ApplyImuFormat(const std::string& format, const std::string& csv_spec, io::ImuReadOptions* ro) {
  if (!io::IsImuFormat(format)) return "--imu-format must be kfgins, binary or csv, got '" + format + "'";
  if (!csv_spec.empty() && format != "csv") return "--imu-csv needs --imu-format csv";
  if (format == "csv" && !csv_spec.empty()) {
    auto f = io::ImuCsvFormatFromSpec(csv_spec);
    if (!f) throw DataError(f.error());
    ro->csv = f.value();
  }
  return "";
}

}  // namespace dgpos::cli
