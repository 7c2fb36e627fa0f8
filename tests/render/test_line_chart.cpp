// SVG line charts: points land where the axes say, labels are escaped, bad charts are refused.
#include <gtest/gtest.h>

#include <stdexcept>

#include "render/line_chart.hpp"

namespace tpgx::render {
namespace {

LineChart two_points() {
  LineChart c;
  c.title = "a <b> & \"c\"";
  c.width = 170;   // plot area x: 70..150 (left 70, right 20)
  c.height = 200;  // plot area y: 40..140 (top 40, bottom 60)
  c.series.push_back({"s", {{10, 0.0}, {1000, 1.0}}, {0, 0, 0}, false});
  c.log_x = true;
  return c;
}

TEST(LineChart, PointsSitOnTheirAxes) {
  // log x from 10^1 to 10^3 over 80 px; y 0..1 over 100 px, upwards.
  const std::string svg = line_chart_svg(two_points());
  EXPECT_NE(svg.find("points=\"70.00,140.00 150.00,40.00 \""), std::string::npos) << svg;
  EXPECT_NE(svg.find(">100<"), std::string::npos) << "a decade tick";
}

TEST(LineChart, EscapesEveryLabel) {
  const std::string svg = line_chart_svg(two_points());
  EXPECT_NE(svg.find("a &lt;b&gt; &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
}

TEST(LineChart, RefusesWhatItCannotDraw) {
  LineChart c = two_points();
  c.series[0].points[0].first = 0;  // log scale
  EXPECT_THROW(line_chart_svg(c), std::invalid_argument);
  c = two_points();
  c.y_max = c.y_min;
  EXPECT_THROW(line_chart_svg(c), std::invalid_argument);
  c = two_points();
  c.series.clear();
  EXPECT_THROW(line_chart_svg(c), std::invalid_argument);
}

}  // namespace
}  // namespace tpgx::render
