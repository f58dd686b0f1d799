#pragma once
/// @file
/// Trajectory CSV (every dgpos trajectory output) and Applanix SBET; layouts in
/// docs/formats.md. Position is WGS-84 geodetic, velocity ENU, attitude roll/pitch/heading of
/// the FRD vehicle axes w.r.t. NED (heading clockwise from north, [0, 360) deg).
#include <string>

#include "dgpos/core/error.hpp"
#include "dgpos/core/trajectory.hpp"

namespace dgpos::io {

/// The mandatory header columns, in this order when written.
inline constexpr const char* kTrajectoryColumns =
    "gps_week,gps_sow,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,heading_deg";
/// The optional standard-deviation columns, written when every record has `sd`.
inline constexpr const char* kTrajectorySdColumns =
    "sd_e_m,sd_n_m,sd_u_m,sd_ve_mps,sd_vn_mps,sd_vu_mps,sd_roll_deg,sd_pitch_deg,sd_heading_deg";

/// Write a trajectory CSV atomically. Comment lines first ("# reference point: ...").
/// lat/lon with 11 decimals (~1 µm), sow with 9 decimals (1 ns), h 4 decimals, velocities
/// 5 decimals, angles 8 decimals.
Result<bool> WriteTrajectoryCsv(const std::string& path, const Trajectory& traj);
/// Format one record as a CSV line (no newline) into `out` (appended); for streaming writers.
void AppendTrajectoryCsvLine(const TrajectoryRecord& r, bool with_sd, std::string* out);

/// Read a trajectory CSV: columns located by header name (order free, extra columns ignored,
/// the sd_* columns optional as a set). Checks finite values, strictly increasing time.
Result<Trajectory> ReadTrajectoryCsv(const std::string& path);

/// Applanix SBET: 17 little-endian doubles per record: GPS sow [s], lat [rad], lon [rad],
/// ellipsoidal height [m], x/y/z velocity [m/s] in the wander frame with wander angle 0
/// (x north, y east, z down), roll, pitch, platform heading [rad], wander angle [rad] (0),
/// body x/y/z acceleration [m/s^2], body x/y/z angular rate [rad/s] (body FRD; dgpos
/// derives these by differencing the trajectory, 0 for a single record).
Result<bool> WriteSbet(const std::string& path, const Trajectory& traj);

}  // namespace dgpos::io
