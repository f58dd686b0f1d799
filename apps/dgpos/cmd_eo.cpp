// dgpos eo: exterior orientation at camera events (docs/photo.md §3).
#include <spdlog/spdlog.h>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/photo_io.hpp"
#include "dgpos/io/trajectory_io.hpp"

namespace {
struct Opts {
  std::string traj, events, camera, crs, calib, out, format = "dgpos";
  std::vector<std::string> set;
};
}  // namespace

DGPOS_COMMAND("eo", "Exterior orientation of the camera at exposure events (EO CSV, Pix4D, Metashape, MicMac)",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--traj", o->traj, "Trajectory CSV (IMU centre)")->required();
  sub.add_option("--events", o->events, "Camera events CSV photo_id,gps_week,gps_sow")->required();
  sub.add_option("--camera", o->camera, "camera.yaml")->required();
  sub.add_option("--crs", o->crs, "Mapping frame: PROJ string or EPSG:code (default: TM centred on the mission)");
  sub.add_option("--calib", o->calib, "calib.json from 'dgpos calibrate': its delay and boresight replace the camera's");
  sub.add_option("--set", o->set, "Override a camera.yaml key, e.g. --set delay_s=0.085");
  sub.add_option("--format", o->format, "dgpos (EO CSV) | pix4d | metashape | micmac")
      ->check(CLI::IsMember({"dgpos", "pix4d", "metashape", "micmac"}));
  sub.add_option("--out", o->out, "Output file")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    auto traj = io::ReadTrajectoryCsv(o->traj).value();
    auto events = io::ReadEvents(o->events).value();
    if (!traj.reference_point.empty() && traj.reference_point.find("IMU") == std::string::npos)
      spdlog::warn("eo: {} refers to '{}', not the IMU centre: the lever arm in camera.yaml is taken from that point",
                   o->traj, traj.reference_point);
    photo::Camera cam = io::ReadCamera(o->camera, o->set).value();
    if (!o->calib.empty()) io::ApplyCalibJson(o->calib, &cam).value();
    const std::string crs = o->crs.empty()
                                ? photo::MappingFrame::MissionTmDefinition(photo::MissionCentralMeridian(traj, events))
                                : o->crs;
    auto frame = photo::MappingFrame::FromDefinition(crs);
    if (!frame.ok()) return cli::UsageError("eo", "--crs: " + frame.error().what);
    auto eo = photo::ComputeExteriorOrientation(traj, events, cam, frame.value());
    if (!eo.ok()) {
      Error e = eo.error();
      e.file = o->events;
      throw DataError(e);
    }
    Result<bool> w = true;
    if (o->format == "dgpos") w = io::WriteEoCsv(o->out, eo.value(), crs);
    else if (o->format == "pix4d") w = io::WritePix4dEo(o->out, eo.value(), crs);
    else if (o->format == "metashape") w = io::WriteMetashapeEo(o->out, eo.value(), crs);
    else w = io::WriteMicMacEo(o->out, eo.value());
    w.value();
    spdlog::info("eo: {} images, delay {:.4f} s, boresight [{:.6f}, {:.6f}, {:.6f}] deg, crs {} -> {}", eo.value().size(),
                 cam.delay_s, cam.boresight.omega / kDeg, cam.boresight.phi / kDeg, cam.boresight.kappa / kDeg, crs, o->out);
    return 0;
  });
});
