#pragma once
/// @file
/// The simulator's scenario file (docs/simulator.md "Scenario file"): YAML in user units
/// (deg, deg/h, deg/sqrt(h), µg, ppm, arcsec), converted once here to the SI sim::Scenario.
/// Absent keys keep the default (the thesis flight, sim::DefaultScenario()); unknown keys are
/// an error naming FILE:LINE:key, so a typo never silently falls back to a default.
#include <string>

#include "dgpos/core/error.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/sim/scenario.hpp"

namespace dgpos::io {

/// Scenario from a loaded config (after --set overrides). `grade_override` (e.g. from
/// --grade), when not empty, replaces imu.grade before the per-term overrides are applied.
/// Errors (wrong type, unknown key, unknown grade, failed Validate) name file, line and key.
Result<sim::Scenario> ScenarioFromConfig(const Config& cfg, const std::string& grade_override = "");

/// The fully resolved scenario as YAML (every key, user units); loading it gives back the
/// same scenario (tested).
std::string ScenarioToYaml(const sim::Scenario& s);

}  // namespace dgpos::io
