#include "dgpos/report/html_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace dgpos::report {
namespace {

TEST(HtmlReport, SelfContainedWithChartsAndPlots) {
  HtmlReport r("Test <mission>");
  r.AddHeading("Section");
  r.AddParagraph("a < b & c");
  r.AddTable({"method", "rms"}, {{"hann", "1.0"}});
  r.AddChart("altitude", "t [s]", "h [m]", {0, 1, 2}, {"h"}, {{900, 901, NAN}});
  r.AddXyPlot("track", "E [m]", "N [m]", {{"strip", {0, 100, 200}, {0, 50, 0}}});
  const std::string html = r.Render();
  EXPECT_EQ(r.num_charts(), 1);
  EXPECT_EQ(r.num_plots(), 1);
  EXPECT_NE(html.find("Dygraph"), std::string::npos);          // library inlined
  EXPECT_EQ(html.find("<script src"), std::string::npos);      // nothing loaded from outside
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // only the SVG namespace
  EXPECT_NE(html.find("Test &lt;mission&gt;"), std::string::npos);
  EXPECT_NE(html.find("[2,null]"), std::string::npos);  // NaN -> a gap in the series
  EXPECT_NE(html.find("<polyline"), std::string::npos);
  EXPECT_THROW(r.AddChart("bad", "x", "y", {0, 1}, {"a"}, {{1}}), std::invalid_argument);
  EXPECT_THROW(r.AddChart("empty", "x", "y", {}, {"a"}, {{}}), std::invalid_argument);
}

TEST(HtmlReport, BarChartHeightsProportionalToValues) {
  HtmlReport r("bars");
  r.AddBarChart("rms", "[arcsec]", {"none", "hann", "ls"}, {"ckf", "akf"}, {{8.0, 2.0, NAN}, {4.0, 1.0, 3.0}});
  EXPECT_EQ(r.num_plots(), 1);
  const std::string html = r.Render();
  // Bar heights in document order: ckf/none, akf/none, ckf/hann, akf/hann, akf/ls (NaN: no bar).
  std::vector<double> h;
  for (size_t p = html.find("<rect x="); p != std::string::npos; p = html.find("<rect x=", p + 1)) {
    const size_t q = html.find("height=\"", p);
    const size_t t = html.find("<title>", p);
    if (t == std::string::npos || t > html.find('>', q) + 1) continue;  // legend boxes have no title
    h.push_back(std::stod(html.substr(q + 8)));
  }
  ASSERT_EQ(h.size(), 5u);
  EXPECT_NEAR(h[1] / h[0], 0.5, 1e-3);
  EXPECT_NEAR(h[2] / h[0], 0.25, 1e-3);
  EXPECT_NEAR(h[4] / h[0], 3.0 / 8.0, 1e-3);
  EXPECT_NE(html.find("svg class=\"xy bar\""), std::string::npos);
  EXPECT_THROW(r.AddBarChart("bad", "y", {"a"}, {"s"}, {{1, 2}}), std::invalid_argument);
  EXPECT_THROW(r.AddBarChart("nan", "y", {"a"}, {"s"}, {{NAN}}), std::invalid_argument);
}

TEST(HtmlReport, EscapesText) { EXPECT_EQ(Escape("<a href=\"x\">&</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;"); }

}  // namespace
}  // namespace dgpos::report
