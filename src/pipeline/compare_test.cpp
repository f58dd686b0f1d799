// compare.csv round trip and errors, and the comparison section of the report.
#include "dgpos/pipeline/compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dgpos/core/units.hpp"
#include "dgpos/report/html_report.hpp"

namespace dgpos::pipeline {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("dgpos_compare_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

CompareRow Row(const std::string& m, const std::string& f, double az_rms) {
  CompareRow r{m, f, {}, {}, {}};
  // mean / std chosen so that rms = sqrt(mean^2 + std^2 (n-1)/n) is not what the row says:
  // the CSV must carry each number as given, not recompute it.
  r.azimuth = {88, 1.5 * kArcsec, 3.25 * kArcsec, az_rms * kArcsec, 9.75 * kArcsec};
  r.roll = {88, -0.5 * kArcsec, 8.0 * kArcsec, 8.125 * kArcsec, 21.5 * kArcsec};
  r.pitch = {88, 0.25 * kArcsec, 8.5 * kArcsec, 8.5 * kArcsec, -20.0 * kArcsec};
  return r;
}

TEST(CompareCsv, RoundTripKeepsEveryNumber) {
  const std::vector<CompareRow> rows = {Row("none", "ckf", 21.5), Row("ls+denoise", "akf", 4.125)};
  const std::string csv = CompareCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "method,filter,azimuth_mean_arcsec,azimuth_std_arcsec,azimuth_rms_arcsec,azimuth_maxdev_arcsec,"
            "roll_mean_arcsec,roll_std_arcsec,roll_rms_arcsec,roll_maxdev_arcsec,"
            "pitch_mean_arcsec,pitch_std_arcsec,pitch_rms_arcsec,pitch_maxdev_arcsec,n_photos");
  auto back = ReadCompareCsv(TempFile("rt.csv", csv));
  ASSERT_TRUE(back.ok()) << back.error().Message();
  ASSERT_EQ(back.value().size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const auto& a = rows[i];
    const auto& b = back.value()[i];
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.filter, b.filter);
    const ComponentStats* sa[3] = {&a.azimuth, &a.roll, &a.pitch};
    const ComponentStats* sb[3] = {&b.azimuth, &b.roll, &b.pitch};
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(sb[c]->n, 88);
      EXPECT_NEAR(sb[c]->mean, sa[c]->mean, 5e-4 * kArcsec);  // 3 decimals in arcsec
      EXPECT_NEAR(sb[c]->std, sa[c]->std, 5e-4 * kArcsec);
      EXPECT_NEAR(sb[c]->rms, sa[c]->rms, 5e-4 * kArcsec);
      EXPECT_NEAR(sb[c]->max_dev, sa[c]->max_dev, 5e-4 * kArcsec);
    }
  }
}

TEST(CompareCsv, ErrorsNameFileLineAndField) {
  std::string csv = CompareCsv({Row("hann", "ckf", 3.0)});
  const std::string bad = csv + "ls,ckf,1,2,x,4,5,6,7,8,9,10,11,12,88\n";
  auto r = ReadCompareCsv(TempFile("bad.csv", bad));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 3);
  EXPECT_EQ(r.error().field, "azimuth_rms_arcsec");
  EXPECT_NE(r.error().Message().find("bad.csv:3"), std::string::npos);
  auto short_row = ReadCompareCsv(TempFile("short.csv", csv + "ls,ckf,1,2\n"));
  ASSERT_FALSE(short_row.ok());
  EXPECT_EQ(short_row.error().line, 3);
  auto header = ReadCompareCsv(TempFile("hdr.csv", "method,filter\nnone,ckf\n"));
  ASSERT_FALSE(header.ok());
  EXPECT_EQ(header.error().line, 1);
  EXPECT_FALSE(ReadCompareCsv(TempFile("empty.csv", csv.substr(0, csv.find('\n') + 1))).ok());  // header only
}

TEST(CompareReport, TableAndOneBarChartPerAxis) {
  const std::vector<CompareRow> rows = {Row("none", "ckf", 21.5), Row("hann", "ckf", 4.0), Row("none", "akf", 9.0),
                                        Row("hann", "akf", 3.5)};
  const std::string html = RenderCompareReport("demo", rows, {"note <1>"});
  EXPECT_NE(html.find("note &lt;1&gt;"), std::string::npos);
  EXPECT_NE(html.find("<td>21.50</td>"), std::string::npos);  // azimuth rms of none/ckf
  size_t bars = 0;
  for (size_t p = html.find("svg class=\"xy bar\""); p != std::string::npos; p = html.find("svg class=\"xy bar\"", p + 1))
    ++bars;
  EXPECT_EQ(bars, 3u);  // azimuth, roll, pitch
  EXPECT_NE(html.find("none / AKF (adaptive): 9"), std::string::npos);
  // The thesis' azimuth RMS of no prefiltering: sqrt(0.025^2 + 0.025^2) deg = 127.3".
  EXPECT_NE(html.find("none / thesis Table 3.2 (real flight): 127.27"), std::string::npos);
}

}  // namespace
}  // namespace dgpos::pipeline
