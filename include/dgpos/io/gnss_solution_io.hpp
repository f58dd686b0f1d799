#pragma once
/// @file
/// GNSS position solutions for loose coupling: RTKLIB `.pos` (llh, GPST; optional velocity
/// columns as written by RTKLIB demo5) and the `kfgins` 7-column text. Layouts in
/// docs/formats.md.
#include <string>

#include "dgpos/core/error.hpp"
#include "dgpos/core/trajectory.hpp"

namespace dgpos::io {

/// RTKLIB .pos with "lat lon height" in degrees and GPST date-time; checks the header says
/// GPST and latitude(deg) (refuses UTC/xyz/enu layouts with a clear error).
Result<GnssSolution> ReadRtklibPos(const std::string& path);
/// Write RTKLIB's llh .pos layout: date time lat lon h Q ns sdn sde sdu sdne sdeu sdun age ratio.
/// `program` names the writer in the header comments.
Result<bool> WriteRtklibPos(const std::string& path, const GnssSolution& sol, const std::string& program = "dgpos");

/// `kfgins` GNSS text: GPS sow [s], lat [deg], lon [deg], ellipsoidal h [m], sd N, E, U [m].
Result<GnssSolution> ReadGnssKfgins(const std::string& path, int gps_week = 0);

/// By format name: "rtklib" (or "pos") / "kfgins".
Result<GnssSolution> ReadGnssSolution(const std::string& path, const std::string& format, int gps_week = 0);

}  // namespace dgpos::io
