#include "dgpos/geodesy/projection.hpp"

#include <proj.h>

#include <cmath>
#include <cstdio>

#include "dgpos/core/units.hpp"

namespace dgpos::geodesy {

struct MapProjection::Impl {
  PJ_CONTEXT* ctx = nullptr;
  PJ* geo_to_grid = nullptr;  // normalised for visualisation: (lon, lat) degrees in, (E, N) out
  PJ* proj_only = nullptr;    // the projection operation itself, for proj_factors
  ~Impl() {
    if (proj_only) proj_destroy(proj_only);
    if (geo_to_grid) proj_destroy(geo_to_grid);
    if (ctx) proj_context_destroy(ctx);
  }
};

MapProjection::MapProjection(std::unique_ptr<Impl> impl, std::string def)
    : impl_(std::move(impl)), definition_(std::move(def)) {}
MapProjection::MapProjection(MapProjection&&) noexcept = default;
MapProjection& MapProjection::operator=(MapProjection&&) noexcept = default;
MapProjection::~MapProjection() = default;

Result<MapProjection> MapProjection::FromDefinition(const std::string& definition) {
  auto impl = std::make_unique<Impl>();
  impl->ctx = proj_context_create();
  proj_log_level(impl->ctx, PJ_LOG_NONE);
  std::string target = definition;
  // A bare "+proj=..." string is a projection; make it a CRS on WGS-84 for PROJ.
  if (target.rfind("+proj", 0) == 0 && target.find("+type=crs") == std::string::npos) {
    if (target.find("+ellps") == std::string::npos && target.find("+datum") == std::string::npos)
      target += " +ellps=WGS84";
    target += " +type=crs";
  }
  PJ* crs = proj_create(impl->ctx, target.c_str());
  if (!crs) return Error{"", 0, "crs", "PROJ cannot parse the definition '" + definition + "'"};
  const PJ_TYPE type = proj_get_type(crs);
  if (type != PJ_TYPE_PROJECTED_CRS) {
    proj_destroy(crs);
    return Error{"", 0, "crs", "'" + definition + "' is not a projected CRS"};
  }
  PJ* op = proj_create_crs_to_crs(impl->ctx, "EPSG:4326", target.c_str(), nullptr);
  if (!op) {
    proj_destroy(crs);
    return Error{"", 0, "crs", "PROJ finds no transformation from WGS-84 to '" + definition + "'"};
  }
  impl->geo_to_grid = proj_normalize_for_visualization(impl->ctx, op);
  proj_destroy(op);
  // proj_factors needs the bare projection (radians in): re-create it from the CRS's PROJ
  // string without "+type=crs".
  const char* ps = proj_as_proj_string(impl->ctx, crs, PJ_PROJ_5, nullptr);
  std::string bare = ps ? ps : "";
  proj_destroy(crs);
  for (const std::string tag : {std::string(" +type=crs"), std::string("+type=crs")}) {
    const size_t k = bare.find(tag);
    if (k != std::string::npos) bare.erase(k, tag.size());
  }
  if (!bare.empty()) impl->proj_only = proj_create(impl->ctx, bare.c_str());
  if (!impl->geo_to_grid || !impl->proj_only)
    return Error{"", 0, "crs", "PROJ failed to set up '" + definition + "'"};
  return MapProjection(std::move(impl), definition);
}

MapProjection MapProjection::TransverseMercator(double lon0, double lat0, double k0, double fe, double fn) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "+proj=tmerc +lat_0=%.12f +lon_0=%.12f +k=%.12f +x_0=%.4f +y_0=%.4f +ellps=WGS84",
                lat0 / kDeg, lon0 / kDeg, k0, fe, fn);
  return std::move(FromDefinition(buf).value());
}

MapProjection MapProjection::Utm(int zone, bool north) {
  DGPOS_CHECK(zone >= 1 && zone <= 60);
  return std::move(FromDefinition("EPSG:" + std::to_string((north ? 32600 : 32700) + zone)).value());
}

GridPoint MapProjection::Forward(double lat, double lon) const {
  PJ_COORD c = proj_coord(lon / kDeg, lat / kDeg, 0, 0);
  PJ_COORD r = proj_trans(impl_->geo_to_grid, PJ_FWD, c);
  return {r.xy.x, r.xy.y};
}

std::pair<double, double> MapProjection::Inverse(const GridPoint& p) const {
  PJ_COORD c = proj_coord(p.easting, p.northing, 0, 0);
  PJ_COORD r = proj_trans(impl_->geo_to_grid, PJ_INV, c);
  return {r.lp.phi * kDeg, r.lp.lam * kDeg};
}

ProjectionFactors MapProjection::Factors(double lat, double lon) const {
  PJ_COORD c = proj_coord(lon, lat, 0, 0);  // radians for proj_factors
  PJ_FACTORS f = proj_factors(impl_->proj_only, c);
  return {f.meridian_convergence, f.meridional_scale};
}

}  // namespace dgpos::geodesy
