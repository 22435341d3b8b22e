// Opens the report's index.html in headless Chromium (Debian packages chromium and
// chromium-driver), takes a screenshot and checks that every figure was laid out and drawn: the
// page's own script writes each figure's box into the DOM (--dump-dom shows it), and in the
// screenshot each box holds non-background pixels. The screenshot stays in the scratch folder
// for a person to look at (docs/REPORT.md describes what it shows).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "handeye/report/compare_report.h"
#include "handeye/test/datasets.h"
#include "report_fixture.h"

namespace handeye::report {
namespace {

namespace fs = std::filesystem;

std::string Chromium() {
  const char* env = std::getenv("HANDEYE_CHROMIUM");
  return env && *env ? env : "chromium";
}

bool HaveChromium() { return std::system((Chromium() + " --version >/dev/null 2>&1").c_str()) == 0; }

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One browser run does both (each run costs seconds): the DOM after the load script, and a
// screenshot of a window taller than the page, at half the device pixel ratio (a quarter of the
// pixels to rasterise; the page is laid out in CSS pixels at the same 1280 px width either way).
constexpr int kWidthPx = 1280, kHeightPx = 12000;
constexpr double kScale = 0.5;

TEST(ReportInBrowser, EveryFigureIsLaidOutAndDrawn) {
  if (!HaveChromium()) {
    if (test::RunningInCi()) FAIL() << "chromium is missing and CI=true (bash scripts/setup.sh installs it)";
    GTEST_SKIP() << "chromium is missing (bash scripts/setup.sh installs it)";
  }
  const fs::path dir = test::ScratchDir("report_browser");
  WriteCompareReport(test::SmallReport(), dir.string());
  const fs::path html = dir / "index.html";
  const fs::path dom = dir / "dom.html";
  const fs::path shot = dir / "screenshot.png";
  const std::string cmd = Chromium() + " --headless --no-sandbox --disable-gpu --hide-scrollbars" +
                          " --force-device-scale-factor=" + std::to_string(kScale) + " --window-size=" +
                          std::to_string(kWidthPx) + "," + std::to_string(kHeightPx) + " --screenshot='" +
                          shot.string() + "' --dump-dom 'file://" + fs::absolute(html).string() + "' >'" +
                          dom.string() + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string text = Read(dom);
  const std::string open = "<pre id=\"figure-boxes\" style=\"display:none\">";
  const std::size_t a = text.find(open);
  ASSERT_NE(a, std::string::npos) << "the page's load script did not run";
  const std::size_t b = text.find("</pre>", a);
  const nlohmann::json boxes = nlohmann::json::parse(text.substr(a + open.size(), b - a - open.size()));
  const std::size_t plots = ReportPlots(test::SmallReport()).size();
  ASSERT_EQ(boxes.at("figures").size(), plots);
  ASSERT_LE(boxes.at("page_height").get<double>(), kHeightPx) << "the page is taller than the screenshot";
  ASSERT_LE(boxes.at("page_width").get<double>(), kWidthPx) << "the page is wider than the window";

  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << shot;
  EXPECT_EQ(img.cols, static_cast<int>(kWidthPx * kScale));
  EXPECT_EQ(img.rows, static_cast<int>(kHeightPx * kScale));
  RecordProperty("screenshot", shot.string());

  // A pixel is background when every channel is above 235 (the page is white, #fff).
  auto ink_fraction = [&](const cv::Rect& r) {
    const cv::Mat roi = img(r & cv::Rect(0, 0, img.cols, img.rows));
    int ink = 0;
    for (int y = 0; y < roi.rows; ++y)
      for (int x = 0; x < roi.cols; ++x) {
        const cv::Vec3b p = roi.at<cv::Vec3b>(y, x);
        ink += p[0] < 235 || p[1] < 235 || p[2] < 235;
      }
    return roi.total() ? static_cast<double>(ink) / static_cast<double>(roi.total()) : 0.0;
  };
  // The right margin beside the 1200 px column is background: the ink test can tell.
  EXPECT_LT(ink_fraction(cv::Rect(img.cols - 15, 0, 15, img.rows)), 0.001);
  for (const nlohmann::json& f : boxes.at("figures")) {
    const std::string id = f.at("id");
    SCOPED_TRACE(id);
    EXPECT_TRUE(f.at("has_svg").get<bool>());
    EXPECT_GT(f.at("elements").get<int>(), 10);
    // Visible: a real size (CSS pixels), inside the page.
    EXPECT_GE(f.at("width").get<double>(), 600.0);
    EXPECT_GE(f.at("height").get<double>(), 250.0);
    const cv::Rect r(static_cast<int>(kScale * f.at("x").get<double>()), static_cast<int>(kScale * f.at("y").get<double>()),
                     static_cast<int>(kScale * f.at("width").get<double>()), static_cast<int>(kScale * f.at("height").get<double>()));
    EXPECT_LE(r.x + r.width, img.cols);
    EXPECT_LE(r.y + r.height, img.rows);
    // Drawn: axes, labels, bars or points cover at least 1 % of the box (a figure's frame alone
    // would cover 0.3 %), and the box is not one flat colour.
    EXPECT_GT(ink_fraction(r), 0.01);
    cv::Scalar mean, stddev;
    cv::meanStdDev(img(r & cv::Rect(0, 0, img.cols, img.rows)), mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
  }
}

}  // namespace
}  // namespace handeye::report
