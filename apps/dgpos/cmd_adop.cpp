// dgpos adop: ambiguity dilution of precision without and with INS (thesis ch. 5).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "dgpos/gnss/adop.hpp"
#include "dgpos/io/atomic_file.hpp"

namespace {

struct Opts {
  std::string imu = "navigation", geometry = "good", out, plot, ins_position = "absolute";
  std::string accumulation = "repeated", weighting = "thesis";
  int sats = 5, epochs = 30;
  double accel = 0.1, dt = 1.0;
};

// SVG of Figs 5.2/5.3/B.1/B.2 (ADOP, log scale) and Fig. 5.4 (volume ratio) for the chosen
// IMU and satellite count: GPS only and INS-aided at A = 0.01, 0.1, 1 m/s², both geometries.
std::string Plot(const dgpos::gnss::AdopOptions& base) {
  using dgpos::gnss::ComputeAdop;
  struct Curve {
    std::string label, color, dash;
    std::vector<dgpos::gnss::AdopEpoch> e;
  };
  std::vector<Curve> curves;
  auto o = base;
  o.imu = dgpos::gnss::ImuGrade::kNone;
  curves.push_back({"GPS only", "#000000", "", ComputeAdop(o)});
  const char* colors[3] = {"#1f77b4", "#2ca02c", "#d62728"};
  int c = 0;
  for (double a : {0.01, 0.1, 1.0}) {
    for (bool good : {true, false}) {
      o = base;
      o.accel_mps2 = a;
      o.good_geometry = good;
      char lab[64];
      std::snprintf(lab, sizeof lab, "A=%g m/s^2 %s", a, good ? "good" : "poor");
      curves.push_back({lab, colors[c], good ? "" : "6,3", ComputeAdop(o)});
    }
    ++c;
  }
  const double W = 420, H = 300, L = 60, B = 40, T = 20;
  const double tmax = base.epochs * base.dt_s;
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << 2 * (W + L) + 40 << "' height='" << H + B + T + 60
    << "' font-family='sans-serif' font-size='11'>\n";
  for (int panel = 0; panel < 2; ++panel) {
    const double x0 = L + panel * (W + L + 40);
    const double ymin = panel == 0 ? -2.0 : 0.0, ymax = panel == 0 ? 1.0 : 5.0;  // log10
    auto X = [&](double t) { return x0 + W * t / tmax; };
    auto Y = [&](double v) { return T + H * (1.0 - (std::log10(std::max(v, 1e-12)) - ymin) / (ymax - ymin)); };
    s << "<rect x='" << x0 << "' y='" << T << "' width='" << W << "' height='" << H << "' fill='none' stroke='#888'/>\n";
    for (int d = static_cast<int>(ymin); d <= static_cast<int>(ymax); ++d)
      s << "<text x='" << x0 - 35 << "' y='" << Y(std::pow(10.0, d)) + 4 << "'>1e" << d << "</text>\n";
    s << "<text x='" << x0 + W / 2 - 40 << "' y='" << T + H + 28 << "'>time [s]</text>\n";
    s << "<text x='" << x0 << "' y='" << T - 5 << "'>" << (panel == 0 ? "ADOP [cycles] (Figs 5.2/5.3/B.1/B.2)" : "search-space volume ratio GPS/INS (Fig. 5.4)") << "</text>\n";
    for (int k = 0; k <= 6; ++k)
      s << "<text x='" << X(tmax * k / 6) - 6 << "' y='" << T + H + 14 << "'>" << tmax * k / 6 << "</text>\n";
    if (panel == 0) s << "<line x1='" << X(0) << "' x2='" << X(tmax) << "' y1='" << Y(0.3) << "' y2='" << Y(0.3) << "' stroke='#aaa' stroke-dasharray='2,2'/>\n";
    for (size_t ci = (panel == 0 ? 0 : 1); ci < curves.size(); ++ci) {
      const auto& cv = curves[ci];
      s << "<polyline fill='none' stroke='" << cv.color << "' stroke-dasharray='" << cv.dash << "' points='";
      for (const auto& e : cv.e) s << X(e.t_s) << "," << Y(panel == 0 ? e.adop : e.volume_ratio) << " ";
      s << "'/>\n";
    }
  }
  for (size_t ci = 0; ci < curves.size(); ++ci)
    s << "<text x='" << L + 10 + 210 * (ci % 4) << "' y='" << T + H + 45 + 14 * (ci / 4) << "' fill='" << curves[ci].color << "'>"
      << curves[ci].label << (curves[ci].dash.empty() ? "" : " (dashed)") << "</text>\n";
  s << "<text x='" << L + 10 << "' y='" << T + H + 45 + 14 * ((curves.size() + 3) / 4) << "' fill='#555'>"
    << "Curves of equal geometry and different A overlap where the acceleration does not change q_delta (docs/adop.md 5)."
    << "</text>\n";
  s << "</svg>\n";
  return s.str();
}

}  // namespace

DGPOS_COMMAND("adop", "Ambiguity dilution of precision without and with INS (thesis ch. 5) -> adop.csv", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--imu", o->imu, "none|navigation|tactical (Table 5.1)");
  sub.add_option("--sats", o->sats, "Satellites in view: 4|5|6");
  sub.add_option("--geometry", o->geometry, "good|poor (extremes of eq. 5.18)");
  sub.add_option("--accel", o->accel, "Vehicle acceleration A [m/s^2]");
  sub.add_option("--epochs", o->epochs, "Number of 1-s epochs K");
  sub.add_option("--dt", o->dt, "Epoch interval [s] (thesis: 1 s)");
  sub.add_option("--ins-position", o->ins_position, "absolute (Table 5.1 initial position sigma) | difference");
  sub.add_option("--ins-accumulation", o->accumulation,
                 "repeated (thesis: every epoch an INS coordinate of the variance at t_K) | sum (each epoch its own, "
                 "independent) | once (one INS coordinate at t_K)");
  sub.add_option("--weighting", o->weighting, "thesis (eq. 5.12 scalar-weighted baseline) | lsq (least squares)");
  sub.add_option("--plot", o->plot, "Also write an SVG plot (Figs 5.2-5.4, B.1, B.2 layout)");
  sub.add_option("--out", o->out, "Output CSV: epoch,t_s,adop,...")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    gnss::AdopOptions a;
    if (o->imu == "none") a.imu = gnss::ImuGrade::kNone;
    else if (o->imu == "navigation") a.imu = gnss::ImuGrade::kNavigation;
    else if (o->imu == "tactical") a.imu = gnss::ImuGrade::kTactical;
    else return cli::UsageError("adop", "--imu must be none, navigation or tactical");
    if (o->geometry != "good" && o->geometry != "poor") return cli::UsageError("adop", "--geometry must be good or poor");
    if (o->ins_position != "absolute" && o->ins_position != "difference")
      return cli::UsageError("adop", "--ins-position must be absolute or difference");
    if (o->accumulation == "repeated") a.ins_accumulation = gnss::InsAccumulation::kRepeated;
    else if (o->accumulation == "sum") a.ins_accumulation = gnss::InsAccumulation::kSum;
    else if (o->accumulation == "once") a.ins_accumulation = gnss::InsAccumulation::kOnce;
    else return cli::UsageError("adop", "--ins-accumulation must be repeated, sum or once");
    if (o->weighting != "thesis" && o->weighting != "lsq") return cli::UsageError("adop", "--weighting must be thesis or lsq");
    a.thesis_weighting = o->weighting == "thesis";
    a.dt_s = o->dt;
    a.good_geometry = o->geometry == "good";
    a.num_sats = o->sats;
    a.accel_mps2 = o->accel;
    a.epochs = o->epochs;
    a.absolute_ins_position = o->ins_position == "absolute";
    std::string why;
    if (!a.Validate(&why)) return cli::UsageError("adop", why);
    const auto r = gnss::ComputeAdop(a);
    std::string csv = "epoch,t_s,adop,adop_gps,adop_closed_form,sigma_delta_m,volume_ratio\n";
    char buf[200];
    for (const auto& e : r) {
      std::snprintf(buf, sizeof buf, "%d,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g\n", e.epoch, e.t_s, e.adop, e.adop_gps, e.adop_closed_form,
                    std::sqrt(e.q_delta_m2), e.volume_ratio);
      csv += buf;
    }
    auto w = io::WriteFileAtomic(o->out, csv);
    if (!w) throw DataError(w.error());
    if (!o->plot.empty()) {
      auto wp = io::WriteFileAtomic(o->plot, Plot(a));
      if (!wp) throw DataError(wp.error());
    }
    return 0;
  });
});
