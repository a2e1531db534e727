// report.html: self-contained, escaped, one SVG per plot, one footprint polygon per capture
// that hit the face, the metrics table; the unroller and the colour scale by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/sim/report/report.hpp"
#include "saflip/sim/report/svg.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(FaceUnroller, GivenAnLShapedAxisThenPointsMapToArcLengthAndHeight) {
  const FaceUnroller u({{0, 0}, {40, 0}, {40, 30}});
  EXPECT_NEAR(u.length_m(), 70.0, 1e-12);
  EXPECT_TRUE(u.unroll({10, -20, 5}).isApprox(Eigen::Vector2d(10, 5)));
  EXPECT_TRUE(u.unroll({60, 10, 7}).isApprox(Eigen::Vector2d(50, 7)));
  // Beyond the ends the first and last segments continue.
  EXPECT_TRUE(u.unroll({-5, -20, 1}).isApprox(Eigen::Vector2d(-5, 1)));
  EXPECT_TRUE(u.unroll({45, 40, 1}).isApprox(Eigen::Vector2d(80, 1)));
}

TEST(ErrorColour, GivenErrorsOnTheScaleThenGreenYellowRedAndGreyForUnknown) {
  EXPECT_EQ(error_colour(0.0), "#1a9850");
  EXPECT_EQ(error_colour(0.75), "#fee08b");
  EXPECT_EQ(error_colour(1.5), "#d73027");
  EXPECT_EQ(error_colour(9.0), "#d73027");
  EXPECT_EQ(error_colour(std::nullopt), "#9e9e9e");
}

TEST(Svg, GivenRangesThenTicksAreNiceAndTextIsEscaped) {
  EXPECT_EQ(svg::nice_ticks(0.0, 10.0, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(svg::nice_ticks(-3.0, 47.0, 6), (std::vector<double>{0, 10, 20, 30, 40}));
  EXPECT_TRUE(svg::nice_ticks(1.0, 1.0).empty());
  EXPECT_EQ(svg::escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
}

ReportData sample_report(const World& world) {
  ReportData d;
  d.title = "plane <wall> & test";
  d.d_view_m = 20.0;
  d.unroller = FaceUnroller({{-80, 0}, {80, 0}});
  d.landmarks_m = {{-20, -20, 20}, {20, -20, 20}};
  ScoringParams prm;
  std::vector<Capture> caps;
  for (int i = 0; i < 5; ++i) {
    const core::ViewPose p{{-20.0 + 10.0 * i, -20.0 + 0.3 * i, 20.0}, std::numbers::pi / 2};
    caps.push_back({static_cast<std::uint32_t>(i), 0, static_cast<std::int64_t>(i) * 2'000'000'000, p, p});
    d.path_m.push_back(p.p_map_m);
    d.viewing_distance_series.emplace_back(2.0 * i, 20.0 - 0.3 * i);
  }
  // One capture looking away from the wall: no footprint, no distance.
  const core::ViewPose away{{0, -20, 60}, -std::numbers::pi / 2};  // high enough to miss the ground too
  caps.push_back({5, 0, 10'000'000'000, away, away});
  FlightScore score;
  score.per_capture.resize(caps.size());
  for (std::size_t i = 0; i + 1 < caps.size(); ++i) {
    score.per_capture[i].d_true_m = 20.0 - 0.3 * static_cast<double>(i);
    score.per_capture[i].forward_overlap = 0.8;
  }
  add_scored_captures(d, world, prm, caps, score, 0);
  d.metrics = {{"coverage", 0.93}, {"final_state", "DONE"}, {"side_overlap", {{"median", nullptr}}}};
  d.events = {{0.0, "IDLE -> TRANSIT: start"}, {9.5, "INSPECT -> HOLD: no <surface>"}};
  return d;
}

TEST(Report, GivenAScoredFlightThenTheHtmlIsSelfContainedWithFourPlotsAndAFootprintPerCaptureOnTheFace) {
  std::string error;
  const auto world = World::create(make_plane_wall(PlaneWallParams{}), error);
  ASSERT_NE(world, nullptr) << error;
  const ReportData d = sample_report(*world);
  ASSERT_EQ(d.captures.size(), 6U);
  EXPECT_TRUE(d.captures[5].footprint_unrolled.empty());
  // The footprint of a camera 20 m from the wall is 2 d tan(alpha / 2) wide along the face.
  double s_min = 1e9, s_max = -1e9;
  for (const auto& p : d.captures[0].footprint_unrolled) {
    s_min = std::min(s_min, p.x());
    s_max = std::max(s_max, p.x());
  }
  EXPECT_NEAR(s_max - s_min, 2.0 * 20.0 * std::tan(0.5 * ScoringParams{}.camera.hfov_rad), 1e-3);
  EXPECT_NEAR(*d.captures[2].viewing_distance_error_m, 0.6, 1e-12);
  EXPECT_EQ(d.forward_overlaps.size(), 5U);

  const std::string html = render_report_html(d);
  EXPECT_EQ(count(html, "<svg"), 4U);
  EXPECT_EQ(count(html, "</svg>"), 4U);
  EXPECT_EQ(count(html, "<polygon"), 5U);  // the capture looking away has none
  EXPECT_EQ(count(html, "<script"), 0U);
  EXPECT_EQ(count(html, "href="), 0U);
  EXPECT_EQ(count(html, "src="), 0U);
  EXPECT_EQ(count(html, "http"), 4U);  // only the SVG namespace URIs
  EXPECT_EQ(count(html, "nan"), 0U);
  EXPECT_NE(html.find("plane &lt;wall&gt; &amp; test"), std::string::npos);
  EXPECT_EQ(html.find("<wall>"), std::string::npos);
  EXPECT_NE(html.find("<td>side_overlap.median</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.93</td>"), std::string::npos);
  EXPECT_NE(html.find("no &lt;surface&gt;"), std::string::npos);
  EXPECT_NE(html.find("W2"), std::string::npos);
}

TEST(Report, GivenAMissionThatFlewNothingThenTheReportStillRendersEveryPlot) {
  const std::string html = render_report_html(ReportData{});
  EXPECT_EQ(count(html, "<svg"), 4U);
  EXPECT_EQ(count(html, "nan"), 0U);
  EXPECT_EQ(count(html, "inf"), 0U);
  EXPECT_EQ(count(html, "<polygon"), 0U);
}

TEST(Report, GivenAnUnwritablePathThenWritingFailsNamingIt) {
  std::string error;
  EXPECT_FALSE(write_report_html("/nonexistent/dir/report.html", ReportData{}, error));
  EXPECT_NE(error.find("/nonexistent/dir/report.html"), std::string::npos);
}

}  // namespace
}  // namespace saflip::sim
