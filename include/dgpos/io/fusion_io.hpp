#pragma once
/// @file
/// YAML -> fusion::Options (user units converted once, docs/fusion.md "Configuration") and
/// the filter-log writer (docs/fusion.md "Filter log").
#include <string>
#include <vector>

#include "dgpos/core/error.hpp"
#include "dgpos/fusion/integrate.hpp"
#include "dgpos/fusion/options.hpp"
#include "dgpos/fusion/tight_coupling.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/io/imu_io.hpp"

namespace dgpos::io {

/// Everything `dgpos integrate` reads from its config.
struct IntegrateConfig {
  fusion::Options options;
  std::string mode = "lc";
  int gps_week = 0;
  std::string imu_file, imu_format = "kfgins";  ///< kfgins | binary | csv
  ImuCsvFormat imu_csv;                          ///< column map when imu_format is csv (imu.csv)
  std::string gnss_file, gnss_format = "kfgins";
  std::string out_file, log_file;
  // Tight coupling (mode tc): RINEX files, base position, GNSS model (docs/formats.md).
  fusion::TightOptions tight;
  std::string rover_file, base_file;
  std::vector<std::string> nav_files;
  bool has_base_xyz = false;
  Eigen::Vector3d base_xyz_m = Eigen::Vector3d::Zero();
};

/// Read the `dgpos integrate` keys (every key optional, defaults as in fusion::Options).
/// Throws DataError naming FILE:LINE and the key for a wrong type or an invalid value.
IntegrateConfig ReadIntegrateConfig(const Config& cfg);

/// Filter log CSV, one line per update: gps_week,gps_sow,kind,dim,innov_1..3,innov_sd_1..3,
/// nis,threshold,accepted,forced,sd_horizontal_m,sd_heading_deg,sd_level_deg. Atomic.
Result<bool> WriteFilterLog(const std::string& path, const std::vector<fusion::UpdateLog>& log);

}  // namespace dgpos::io
