// dgpos spectrum: Welch PSD or amplitude spectrum of a series (docs/signal.md section 6).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "command.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/series_io.hpp"
#include "dgpos/signal/spectrum.hpp"

namespace {
struct Opts {
  std::string in, out, kind = "welch", plot;
  double rate = 0;
  int nperseg = 1024;
};

// Log-log SVG plot of a spectrum (DC bin left out).
std::string Svg(const dgpos::signal::Spectrum& s, const std::string& ylabel) {
  const double W = 800, H = 500, L = 80, R = 20, T = 20, B = 60;
  double fmin = 1e300, fmax = 0, vmin = 1e300, vmax = 0;
  for (size_t k = 1; k < s.f_hz.size(); ++k) {
    if (!(s.value[k] > 0)) continue;
    fmin = std::min(fmin, s.f_hz[k]);
    fmax = std::max(fmax, s.f_hz[k]);
    vmin = std::min(vmin, s.value[k]);
    vmax = std::max(vmax, s.value[k]);
  }
  std::string out = "<svg xmlns='http://www.w3.org/2000/svg' width='800' height='500'>\n"
                    "<rect width='800' height='500' fill='white'/>\n";
  if (fmax <= fmin || vmax <= vmin) return out + "</svg>\n";
  const double lf0 = std::log10(fmin), lf1 = std::log10(fmax);
  const double lv0 = std::floor(std::log10(vmin)), lv1 = std::ceil(std::log10(vmax));
  auto X = [&](double f) { return L + (std::log10(f) - lf0) / (lf1 - lf0) * (W - L - R); };
  auto Y = [&](double v) { return T + (lv1 - std::log10(v)) / (lv1 - lv0) * (H - T - B); };
  out += "<polyline fill='none' stroke='#1f77b4' stroke-width='1' points='";
  char buf[64];
  for (size_t k = 1; k < s.f_hz.size(); ++k) {
    if (!(s.value[k] > 0)) continue;
    std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(s.f_hz[k]), Y(s.value[k]));
    out += buf;
  }
  out += "'/>\n";
  std::snprintf(buf, sizeof buf, "%.1f", H - B);
  out += "<line x1='80' y1='" + std::string(buf) + "' x2='780' y2='" + buf + "' stroke='black'/>\n";
  out += "<line x1='80' y1='20' x2='80' y2='" + std::string(buf) + "' stroke='black'/>\n";
  for (double e = lv0; e <= lv1; e += 1) {
    std::snprintf(buf, sizeof buf, "<text x='5' y='%.1f' font-size='12'>1e%d</text>\n", Y(std::pow(10, e)) + 4,
                  static_cast<int>(e));
    out += buf;
  }
  for (double e = std::ceil(lf0); e <= lf1; e += 1) {
    std::snprintf(buf, sizeof buf, "<text x='%.1f' y='%.1f' font-size='12'>%g Hz</text>\n", X(std::pow(10, e)) - 10,
                  H - B + 18, std::pow(10, e));
    out += buf;
  }
  out += "<text x='350' y='490' font-size='14'>frequency [Hz], log scale</text>\n";
  out += "<text x='90' y='35' font-size='14'>" + ylabel + "</text>\n</svg>\n";
  return out;
}
}  // namespace

DGPOS_COMMAND("spectrum", "Welch PSD (default) or amplitude spectrum of a series file, CSV and optional SVG plot",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--in", o->in, "Series file, one value per line")->required();
  sub.add_option("--rate", o->rate, "Sampling rate FS [Hz]")->required();
  sub.add_option("--out", o->out, "Output SPEC.csv: f_hz,psd (unit^2/Hz) or f_hz,amplitude (unit)")->required();
  sub.add_option("--kind", o->kind, "welch|amplitude (default welch)");
  sub.add_option("--nperseg", o->nperseg, "Welch segment length (default 1024, Hann, 50 % overlap)");
  sub.add_option("--plot", o->plot, "Also write a log-log SVG plot to this file");
  return dgpos::cli::Runner([o]() {
    if (!(o->rate > 0)) return dgpos::cli::UsageError("spectrum", "--rate must be > 0");
    if (o->kind != "welch" && o->kind != "amplitude")
      return dgpos::cli::UsageError("spectrum", "--kind must be welch|amplitude");
    if (o->nperseg < 16) return dgpos::cli::UsageError("spectrum", "--nperseg must be >= 16");
    auto x = dgpos::io::ReadSeries(o->in);
    if (!x) throw dgpos::DataError(x.error());
    if (x.value().size() < 16)
      throw dgpos::DataError(o->in, 0, "value", "need at least 16 values for a spectrum");
    const bool welch = o->kind == "welch";
    const dgpos::signal::Spectrum s = welch ? dgpos::signal::WelchPsd(x.value(), o->rate, o->nperseg)
                                            : dgpos::signal::AmplitudeSpectrum(x.value(), o->rate);
    auto r = dgpos::io::WriteColumnsCsv(o->out, {"f_hz", welch ? "psd" : "amplitude"}, {s.f_hz, s.value});
    if (!r) throw dgpos::DataError(r.error());
    if (!o->plot.empty()) {
      auto p = dgpos::io::WriteFileAtomic(o->plot, Svg(s, welch ? "PSD [unit^2/Hz]" : "amplitude [unit]"));
      if (!p) throw dgpos::DataError(p.error());
    }
    spdlog::info("{} bins, {:.4f} Hz resolution", s.f_hz.size(), s.f_hz.size() > 1 ? s.f_hz[1] : 0.0);
    return 0;
  });
});
