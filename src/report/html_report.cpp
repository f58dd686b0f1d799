#include "dgpos/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

extern const char* const kDygraphsJs;
extern const char* const kDygraphsCss;

namespace dgpos::report {
namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string JsString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') { o += '\\'; o += c; }
    else if (c == '<') o += "\\u003c";
    else if (c == '\n') o += "\\n";
    else o += c;
  }
  return o + "\"";
}

}  // namespace

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::AddHeading(const std::string& text, int level) {
  level = std::clamp(level, 1, 4);
  body_ += "<h" + std::to_string(level) + ">" + Escape(text) + "</h" + std::to_string(level) + ">\n";
}
void HtmlReport::AddParagraph(const std::string& text) { body_ += "<p>" + Escape(text) + "</p>\n"; }
void HtmlReport::AddNote(const std::string& text) { body_ += "<p class=\"note\">" + Escape(text) + "</p>\n"; }

void HtmlReport::AddTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table><thead><tr>";
  for (const auto& h : header) body_ += "<th>" + Escape(h) + "</th>";
  body_ += "</tr></thead><tbody>\n";
  for (const auto& r : rows) {
    body_ += "<tr>";
    for (const auto& c : r) body_ += "<td>" + Escape(c) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</tbody></table>\n";
}

void HtmlReport::AddChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                          const std::vector<double>& x, const std::vector<std::string>& names,
                          const std::vector<std::vector<double>>& y, bool log_y, bool log_x) {
  if (x.empty()) throw std::invalid_argument("chart '" + title + "': no data");
  if (names.size() != y.size() || names.empty()) throw std::invalid_argument("chart '" + title + "': names/series mismatch");
  for (const auto& s : y)
    if (s.size() != x.size()) throw std::invalid_argument("chart '" + title + "': series length mismatch");
  const std::string id = "chart" + std::to_string(num_charts_++);
  body_ += "<div class=\"chart\"><div class=\"ctitle\">" + Escape(title) + "</div><div id=\"" + id +
           "\" class=\"dg\"></div></div>\n";
  std::string data = "[";
  for (size_t i = 0; i < x.size(); ++i) {
    data += "[" + Num(x[i]);
    for (const auto& s : y) data += "," + Num(s[i]);
    data += "],";
  }
  data += "]";
  std::string labels = "[" + JsString(x_label);
  for (const auto& n : names) labels += "," + JsString(n);
  labels += "]";
  scripts_ += "charts.push(new Dygraph(document.getElementById('" + id + "')," + data + ",{labels:" + labels +
              ",xlabel:" + JsString(x_label) + ",ylabel:" + JsString(y_label) + ",logscale:" + (log_y ? "true" : "false") +
              (log_x ? ",axes:{x:{logscale:true}}" : "") + ",legend:'always',connectSeparatedPoints:false,width:900,height:320}));\n";
}

void HtmlReport::AddXyPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                           const std::vector<XySeries>& series, bool equal_axes) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  size_t npts = 0;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("plot '" + title + "': x/y size mismatch");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]); y1 = std::max(y1, s.y[i]);
      ++npts;
    }
  }
  if (npts == 0) throw std::invalid_argument("plot '" + title + "': no data");
  if (x1 - x0 < 1e-12) { x0 -= 1; x1 += 1; }
  if (y1 - y0 < 1e-12) { y0 -= 1; y1 += 1; }
  const double W = 860, H = equal_axes ? std::clamp(860 * (y1 - y0) / (x1 - x0), 200.0, 700.0) : 400, m = 80;
  double sx = (W - 2 * m) / (x1 - x0), sy = (H - 2 * m) / (y1 - y0);
  if (equal_axes) sx = sy = std::min(sx, sy);
  auto X = [&](double v) { return m + (v - x0) * sx; };
  auto Y = [&](double v) { return H - m - (v - y0) * sy; };
  char b[256];
  std::string svg = "<div class=\"chart\"><div class=\"ctitle\">" + Escape(title) + "</div><svg class=\"xy\" width=\"" +
                    Num(W) + "\" height=\"" + Num(H) + "\" xmlns=\"http://www.w3.org/2000/svg\">";
  svg += "<rect x=\"" + Num(m) + "\" y=\"" + Num(m) + "\" width=\"" + Num(W - 2 * m) + "\" height=\"" + Num(H - 2 * m) +
         "\" fill=\"none\" stroke=\"#888\"/>";
  for (int k = 0; k <= 4; ++k) {  // axis ticks
    const double xv = x0 + (x1 - x0) * k / 4, yv = y0 + (y1 - y0) * k / 4;
    std::snprintf(b, sizeof b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">%.8g</text>", X(xv), H - m + 16, xv);
    svg += b;
    std::snprintf(b, sizeof b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"end\">%.8g</text>", m - 4, Y(yv) + 4, yv);
    svg += b;
  }
  svg += "<text x=\"" + Num(W / 2) + "\" y=\"" + Num(H - 14) + "\" text-anchor=\"middle\" font-size=\"12\">" + Escape(x_label) + "</text>";
  svg += "<text x=\"14\" y=\"" + Num(H / 2) + "\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 14 " + Num(H / 2) +
         ")\">" + Escape(y_label) + "</text>";
  int ci = 0;
  double ly = m + 14;
  for (const auto& s : series) {
    const std::string col = s.color.empty() ? kPalette[ci++ % 8] : s.color;
    if (s.line) {
      std::string pts;
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        std::snprintf(b, sizeof b, "%.1f,%.1f ", X(s.x[i]), Y(s.y[i]));
        pts += b;
      }
      svg += "<polyline fill=\"none\" stroke=\"" + col + "\" stroke-width=\"1.2\" points=\"" + pts + "\"/>";
    } else {
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        std::snprintf(b, sizeof b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"%s\"/>", X(s.x[i]), Y(s.y[i]), col.c_str());
        svg += b;
      }
    }
    std::snprintf(b, sizeof b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"10\" height=\"10\" fill=\"%s\"/>", W - m - 150, ly - 9, col.c_str());
    svg += b;
    svg += "<text x=\"" + Num(W - m - 135) + "\" y=\"" + Num(ly) + "\" font-size=\"11\">" + Escape(s.name) + "</text>";
    ly += 14;
  }
  svg += "</svg></div>\n";
  body_ += svg;
  ++num_plots_;
}

void HtmlReport::AddBarChart(const std::string& title, const std::string& y_label,
                             const std::vector<std::string>& categories, const std::vector<std::string>& series,
                             const std::vector<std::vector<double>>& values) {
  if (values.size() != series.size()) throw std::invalid_argument("bar chart '" + title + "': series/values mismatch");
  double vmax = 0.0;
  size_t nfinite = 0;
  for (const auto& v : values) {
    if (v.size() != categories.size()) throw std::invalid_argument("bar chart '" + title + "': categories/values mismatch");
    for (double x : v)
      if (std::isfinite(x)) { vmax = std::max(vmax, x); ++nfinite; }
  }
  if (nfinite == 0 || categories.empty()) throw std::invalid_argument("bar chart '" + title + "': no data");
  if (!(vmax > 0.0)) vmax = 1.0;
  const double W = 860, H = 400, ml = 70, mr = 20, mt = 30, mb = 90;
  const double gw = (W - ml - mr) / static_cast<double>(categories.size());
  const double bw = 0.8 * gw / static_cast<double>(std::max<size_t>(1, series.size()));
  auto Y = [&](double v) { return H - mb - v / vmax * (H - mt - mb); };
  char b[320];
  std::string svg = "<div class=\"chart\"><div class=\"ctitle\">" + Escape(title) + "</div><svg class=\"xy bar\" width=\"" +
                    Num(W) + "\" height=\"" + Num(H) + "\" xmlns=\"http://www.w3.org/2000/svg\">";
  for (int k = 0; k <= 4; ++k) {  // horizontal grid with values
    const double v = vmax * k / 4;
    std::snprintf(b, sizeof b, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                  "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"end\">%.3g</text>",
                  ml, W - mr, Y(v), Y(v), ml - 4, Y(v) + 4, v);
    svg += b;
  }
  svg += "<text x=\"14\" y=\"" + Num((H - mb + mt) / 2) + "\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 14 " +
         Num((H - mb + mt) / 2) + ")\">" + Escape(y_label) + "</text>";
  for (size_t c = 0; c < categories.size(); ++c) {
    const double x0 = ml + gw * c + 0.1 * gw;
    for (size_t s = 0; s < series.size(); ++s) {
      const double v = values[s][c];
      if (!std::isfinite(v)) continue;
      std::snprintf(b, sizeof b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"><title>",
                    x0 + bw * s, Y(std::max(v, 0.0)), bw * 0.95, H - mb - Y(std::max(v, 0.0)), kPalette[s % 8]);
      svg += b;
      svg += Escape(categories[c] + " / " + series[s]) + ": " + Num(v) + "</title></rect>";
    }
    const double xc = ml + gw * (c + 0.5);
    std::snprintf(b, sizeof b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"end\" transform=\"rotate(-40 %.1f %.1f)\">",
                  xc, H - mb + 14, xc, H - mb + 14);
    svg += b;
    svg += Escape(categories[c]) + "</text>";
  }
  svg += "<line x1=\"" + Num(ml) + "\" x2=\"" + Num(W - mr) + "\" y1=\"" + Num(H - mb) + "\" y2=\"" + Num(H - mb) +
         "\" stroke=\"#888\"/>";
  double lx = W - mr - 150 * static_cast<double>(series.size());
  for (size_t s = 0; s < series.size(); ++s, lx += 150) {
    std::snprintf(b, sizeof b, "<rect x=\"%.1f\" y=\"8\" width=\"10\" height=\"10\" fill=\"%s\"/>", lx, kPalette[s % 8]);
    svg += b;
    svg += "<text x=\"" + Num(lx + 14) + "\" y=\"17\" font-size=\"11\">" + Escape(series[s]) + "</text>";
  }
  svg += "</svg></div>\n";
  body_ += svg;
  ++num_plots_;
}

std::string HtmlReport::Render() const {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Escape(title_) + "</title>\n<style>";
  h += kDygraphsCss;
  h += "\nbody{font-family:sans-serif;max-width:980px;margin:1em auto;color:#222}table{border-collapse:collapse;margin:.5em 0}"
       "td,th{border:1px solid #bbb;padding:2px 8px;font-size:13px;text-align:right;overflow-wrap:anywhere}th{background:#eee}"
       ".chart{margin:1em 0}.ctitle{font-weight:bold;margin-bottom:4px}.note{background:#fff7e0;border-left:4px solid #e0a000;padding:6px}"
       "</style>\n<script>";
  h += kDygraphsJs;
  h += "</script></head><body>\n<h1>" + Escape(title_) + "</h1>\n" + body_;
  // Self-check for headless tests: errors and empty charts are written into #dgpos-status.
  h += "<div id=\"dgpos-status\" style=\"display:none\"></div>\n";
  h += "<script>\nvar dgposErrors=[];window.addEventListener('error',function(e){dgposErrors.push(String(e.message));});\n"
       "var charts=[];\ntry{\n" + scripts_ +
       "}catch(e){dgposErrors.push(String(e));}\n"
       "(function(){var empty=0;var divs=document.querySelectorAll('.dg');for(var i=0;i<divs.length;i++){"
       "if(!divs[i].querySelector('canvas'))empty++;}"
       "document.getElementById('dgpos-status').textContent=(dgposErrors.length||empty?'FAIL':'OK')+' charts='+divs.length+"
       "' empty='+empty+' plots='+document.querySelectorAll('svg.xy').length+' errors='+JSON.stringify(dgposErrors);})();\n"
       "</script>\n</body></html>\n";
  return h;
}

}  // namespace dgpos::report
