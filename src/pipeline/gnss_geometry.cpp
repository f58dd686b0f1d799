// DOP and ADOP of the mission's real satellite geometry (docs/adop.md §7).
#include "dgpos/pipeline/gnss_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace dgpos::pipeline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double EpochsTo(const std::vector<gnss::AdopEpoch>& r, double thr, bool ins) {
  for (const auto& e : r)
    if ((ins ? e.adop : e.adop_gps) <= thr) return e.epoch;
  return kNaN;
}

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const char* GradeName(gnss::ImuGrade g) {
  return g == gnss::ImuGrade::kNavigation ? "navigation" : g == gnss::ImuGrade::kTactical ? "tactical" : "none";
}

}  // namespace

gnss::ImuGrade AdopGradeForMission(const std::string& grade) {
  return grade == "tactical" || grade == "consumer" ? gnss::ImuGrade::kTactical : gnss::ImuGrade::kNavigation;
}

GnssGeometrySeries ComputeGnssGeometry(const std::vector<gnss::RtkEpochResult>& rtk, const GnssGeometryOptions& opt) {
  GnssGeometrySeries g;
  g.options = opt;
  g.w_adop_ins.resize(opt.imus.size());
  g.w_epochs_ins.resize(opt.imus.size());
  if (rtk.empty()) return g;
  gnss::AdopOptions ao;  // Table 5.1 sigmas, L1, thesis weighting and accumulation
  ao.accel_mps2 = opt.accel_mps2;
  // Per epoch: DOP and single-epoch ADOP.
  std::vector<std::vector<Eigen::Vector3d>> los(rtk.size());
  std::vector<double> dts;
  for (size_t i = 0; i < rtk.size(); ++i) {
    const auto& e = rtk[i];
    g.t_s.push_back(SecondsBetween(e.t, rtk.front().t));
    if (i > 0) dts.push_back(g.t_s[i] - g.t_s[i - 1]);
    g.num_sats.push_back(e.num_sats);
    g.quality.push_back(e.quality);
    for (const auto& s : e.sat_geometry) los[i].push_back(gnss::LosFromAzEl(s.azimuth_rad, s.elevation_rad));
    const auto d = gnss::ComputeDop(los[i]);
    g.gdop.push_back(d ? d->gdop : kNaN);
    g.pdop.push_back(d ? d->pdop : kNaN);
    g.hdop.push_back(d ? d->hdop : kNaN);
    g.vdop.push_back(d ? d->vdop : kNaN);
    const int m = static_cast<int>(los[i].size());
    g.adop_single.push_back(m >= 4 ? std::pow(gnss::AdopClosedFormGps(m, ao.code_sigma_m, ao.phase_sigma_m, ao.wavelength_m),
                                              0.5 / (m - 1))
                                   : kNaN);
  }
  g.nominal_dt_s = dts.empty() ? 1.0 : Median(dts);
  if (!(g.nominal_dt_s > 0.0)) g.nominal_dt_s = 1.0;

  // INS coordinate variance at the window's k-th epoch (age k·dt), per grade, once.
  const int L = std::max(opt.max_epochs, opt.window_epochs);
  std::vector<double> ages;
  for (int k = 1; k <= L; ++k) ages.push_back(k * g.nominal_dt_s);
  std::vector<std::vector<double>> qtab;
  for (auto imu : opt.imus) {
    gnss::AdopOptions o = ao;
    o.imu = imu;
    qtab.push_back(gnss::InsCoordinateVariance(o, ages));
  }

  const size_t stride = std::max<size_t>(1, (rtk.size() + opt.max_windows - 1) / std::max<size_t>(1, opt.max_windows));
  for (size_t j = 0; j < rtk.size(); j += stride) {
    const auto& sats0 = rtk[j].sat_geometry;
    if (rtk[j].quality == 0 || sats0.size() < 4) continue;  // eq. 5.10 needs a code baseline
    // The window: the same satellites, in the same order, while all stay in view.
    std::vector<std::vector<Eigen::Vector3d>> wl;
    std::vector<double> wt;
    for (size_t k = j; k < rtk.size() && static_cast<int>(wl.size()) < L; ++k) {
      if (k > j && (rtk[k].quality == 0 || g.t_s[k] - g.t_s[k - 1] > 1.5 * g.nominal_dt_s)) break;
      std::map<gnss::SatId, size_t> idx;
      for (size_t s = 0; s < rtk[k].sat_geometry.size(); ++s) idx[rtk[k].sat_geometry[s].sat] = s;
      std::vector<Eigen::Vector3d> l;
      for (const auto& s : sats0) {
        auto it = idx.find(s.sat);
        if (it == idx.end()) break;
        l.push_back(los[k][it->second]);
      }
      if (l.size() != sats0.size()) break;
      wl.push_back(std::move(l));
      wt.push_back(static_cast<double>(wl.size()) * g.nominal_dt_s);
    }
    g.w_t_s.push_back(g.t_s[j]);
    g.w_num_sats.push_back(static_cast<int>(sats0.size()));
    const std::vector<double> zero(wl.size(), 0.0);
    const int W = opt.window_epochs;
    const size_t n1 = std::min(wl.size(), static_cast<size_t>(W));
    // The first W epochs, then the rest only if the threshold is not reached yet
    // (kRepeated costs O(K²) per window).
    auto run = [&](size_t n, const gnss::AdopOptions& o, const std::vector<double>& q) {
      return gnss::AdopOverEpochs({wl.begin(), wl.begin() + n}, {wt.begin(), wt.begin() + n}, {q.begin(), q.begin() + n}, o);
    };
    auto gps = run(n1, ao, zero);
    g.w_adop_gps.push_back(static_cast<int>(gps.size()) >= W ? gps[W - 1].adop_gps : kNaN);
    double k_gps = EpochsTo(gps, opt.adop_threshold, false);
    if (!std::isfinite(k_gps) && wl.size() > n1) k_gps = EpochsTo(run(wl.size(), ao, zero), opt.adop_threshold, false);
    g.w_epochs_gps.push_back(k_gps);
    for (size_t gi = 0; gi < opt.imus.size(); ++gi) {
      gnss::AdopOptions o = ao;
      o.imu = opt.imus[gi];
      const auto r = run(n1, o, qtab[gi]);
      double k_ins = EpochsTo(r, opt.adop_threshold, true);
      g.w_adop_ins[gi].push_back(static_cast<int>(r.size()) >= W ? r[W - 1].adop : kNaN);
      if (!std::isfinite(k_ins) && wl.size() > n1) k_ins = EpochsTo(run(wl.size(), o, qtab[gi]), opt.adop_threshold, true);
      g.w_epochs_ins[gi].push_back(k_ins);
    }
  }
  return g;
}

static int CountFinite(const std::vector<double>& v) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
}

nlohmann::json GnssGeometryFigures(const GnssGeometrySeries& g) {
  nlohmann::json j;
  double pmax = kNaN;
  for (double p : g.pdop)
    if (std::isfinite(p) && !(p <= pmax)) pmax = p;
  int below5 = 0, no_dop = 0;
  for (size_t i = 0; i < g.num_sats.size(); ++i) {
    below5 += g.num_sats[i] < 5;
    no_dop += !std::isfinite(g.pdop[i]);
  }
  j["epochs"] = g.t_s.size();
  j["pdop_median"] = Num(Median(g.pdop));
  j["pdop_max"] = Num(pmax);
  j["hdop_median"] = Num(Median(g.hdop));
  j["vdop_median"] = Num(Median(g.vdop));
  j["epochs_below_5_sats"] = below5;
  j["epochs_without_dop"] = no_dop;
  j["adop_single_epoch_median"] = Num(Median(g.adop_single));
  j["adop_window_epochs"] = g.options.window_epochs;
  j["adop_threshold"] = g.options.adop_threshold;
  j["adop_windows"] = g.w_t_s.size();
  j["adop_window_gps_median"] = Num(Median(g.w_adop_gps));
  j["epochs_to_adop_threshold_gps_median"] = Num(Median(g.w_epochs_gps));  // over the windows reaching it
  j["windows_reaching_threshold_gps"] = CountFinite(g.w_epochs_gps);
  if (!g.options.imus.empty()) {
    j["adop_imu"] = GradeName(g.options.imus.front());
    j["adop_window_ins_median"] = Num(Median(g.w_adop_ins.front()));
    j["epochs_to_adop_threshold_ins_median"] = Num(Median(g.w_epochs_ins.front()));
    j["windows_reaching_threshold_ins"] = CountFinite(g.w_epochs_ins.front());
  }
  return j;
}

}  // namespace dgpos::pipeline
