#pragma once
/// @file
/// A self-contained HTML report: headings, text, tables, time-series charts (dygraphs, inlined
/// from Debian's libjs-dygraphs at build time) and x-y plots drawn as inline SVG (ground
/// tracks, residual maps). No network access is needed to open it.
#include <string>
#include <vector>

namespace dgpos::report {

/// One x-y series for an SVG plot.
struct XySeries {
  std::string name;
  std::vector<double> x, y;
  bool line = true;         ///< connect points (false: markers only)
  std::string color = "";   ///< CSS colour; "" picks from a palette
};

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void AddHeading(const std::string& text, int level = 2);
  /// Plain text paragraph (escaped).
  void AddParagraph(const std::string& text);
  /// A note box (escaped), e.g. where the simulation differs from the thesis.
  void AddNote(const std::string& text);
  /// Table; cells escaped.
  void AddTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  /// Time-series chart: x (e.g. time [s]) and one column per series; NaN = missing.
  /// `log_y` for spectra. Throws std::invalid_argument on mismatched sizes or empty data.
  void AddChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                const std::vector<double>& x, const std::vector<std::string>& names,
                const std::vector<std::vector<double>>& y, bool log_y = false, bool log_x = false);
  /// x-y plot as inline SVG with equal axis scaling when `equal_axes`.
  void AddXyPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                 const std::vector<XySeries>& series, bool equal_axes = true);

  /// Grouped bar chart as inline SVG: one group per category (x axis), one bar per series
  /// (values[series][category]; NaN = no bar). Throws std::invalid_argument on mismatched
  /// sizes or no finite value.
  void AddBarChart(const std::string& title, const std::string& y_label, const std::vector<std::string>& categories,
                   const std::vector<std::string>& series, const std::vector<std::vector<double>>& values);

  /// The whole document.
  std::string Render() const;
  /// Number of charts (dygraphs) and SVG plots added.
  int num_charts() const { return num_charts_; }
  int num_plots() const { return num_plots_; }

 private:
  std::string title_;
  std::string body_;
  std::string scripts_;
  int num_charts_ = 0, num_plots_ = 0;
};

/// HTML-escape text.
std::string Escape(const std::string& s);

}  // namespace dgpos::report
