// Checks a report.html as headless Chromium rendered it (tests/scenario/report_render.cmake):
//   report_render_check RUN_DIR DOM.html SCREENSHOT.png
// DOM.html is Chromium's --dump-dom of the report (the document after parsing), SCREENSHOT.png its
// --screenshot. Every section must be present; the sections whose input the run wrote must hold
// drawn elements (SVG with class="data", the overlay <img>), the others must say the input is
// absent; and the screenshot must show coloured plot lines, not a blank or unstyled page.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

namespace {

// Pixels whose channels differ by at least this are "coloured" (plot lines, bands), not text.
constexpr int kColouredChannelSpread = 80;
// A report with its trajectory, error, health and timing plots paints far more than this many
// coloured pixels; an empty or failed render paints none.
constexpr long kMinColouredPixels = 20000;

int failures = 0;

void fail(const std::string& what) {
  std::fprintf(stderr, "report_render_check: FAIL: %s\n", what.c_str());
  ++failures;
}

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string section_of(const std::string& dom, const std::string& id) {
  const std::size_t begin = dom.find("<section id=\"" + id + "\">");
  if (begin == std::string::npos) return {};
  return dom.substr(begin, dom.find("</section>", begin) - begin);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

// The section must hold at least `min` elements starting with `element` that are data.
void expect_drawn(const std::string& dom, const std::string& id, const std::string& element,
                  std::size_t min) {
  const std::string s = section_of(dom, id);
  const std::size_t n = count_of(s, element);
  std::printf("  #%s: %zu x %s\n", id.c_str(), n, element.c_str());
  if (n < min) fail("#" + id + " has " + std::to_string(n) + " '" + element + "', expected >= " + std::to_string(min));
  if (s.find("class=\"absent\"") != std::string::npos) fail("#" + id + " says its input is absent");
}

void expect_absent(const std::string& dom, const std::string& id, const std::string& phrase) {
  const std::string s = section_of(dom, id);
  std::printf("  #%s: absent (%s)\n", id.c_str(), phrase.c_str());
  if (s.find("class=\"absent\"") == std::string::npos || s.find(phrase) == std::string::npos) {
    fail("#" + id + " neither drawn nor stating '" + phrase + "'");
  }
  if (s.find("class=\"data\"") != std::string::npos) fail("#" + id + " draws data it does not have");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: report_render_check RUN_DIR DOM.html SCREENSHOT.png\n");
    return 2;
  }
  const std::filesystem::path run(argv[1]);
  const std::string dom = read_file(argv[2]);
  if (dom.find("<h1>deckloc run report</h1>") == std::string::npos) fail("DOM lacks the report title");
  for (const char* id :
       {"top-view", "error", "uncertainty", "health", "calibration", "overlay", "timing"}) {
    if (section_of(dom, id).empty()) fail(std::string("section #") + id + " missing");
  }
  // Ground truth and two odometries: at least three tracks in the top view and two error curves.
  expect_drawn(dom, "top-view", "<polyline class=\"data\"", 3);
  expect_drawn(dom, "error", "<polyline class=\"data\"", 2);
  if (std::filesystem::exists(run / "fused_uncertainty.csv")) {
    expect_drawn(dom, "uncertainty", "<polyline class=\"data\"", 2);
  } else {
    expect_absent(dom, "uncertainty", "No fused_uncertainty.csv");
  }
  std::ifstream health(run / "health.csv");
  std::string line;
  std::size_t health_rows = 0;
  while (std::getline(health, line)) ++health_rows;
  if (health_rows > 1) {
    expect_drawn(dom, "health", "<rect class=\"data\"", 1);
  } else {
    expect_absent(dom, "health", "no readable state rows");
  }
  if (std::filesystem::exists(run / "extrinsic.csv")) {
    expect_drawn(dom, "calibration", "<polyline class=\"data\"", 3);
  } else {
    expect_absent(dom, "calibration", "no calibration estimate");
  }
  if (std::filesystem::exists(run / "overlay.png")) {
    expect_drawn(dom, "overlay", "<img class=\"data\"", 1);
  } else {
    expect_absent(dom, "overlay", "overlay.png is absent");
  }
  expect_drawn(dom, "timing", "<polyline class=\"data\"", 2);

  const cv::Mat shot = cv::imread(argv[3], cv::IMREAD_COLOR);
  if (shot.empty()) {
    fail(std::string(argv[3]) + ": no screenshot");
  } else {
    long coloured = 0;
    for (int y = 0; y < shot.rows; ++y) {
      for (int x = 0; x < shot.cols; ++x) {
        const cv::Vec3b c = shot.at<cv::Vec3b>(y, x);
        const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
        if (hi - lo >= kColouredChannelSpread) ++coloured;
      }
    }
    std::printf("  screenshot %dx%d: %ld coloured pixels\n", shot.cols, shot.rows, coloured);
    if (coloured < kMinColouredPixels) {
      fail("screenshot has " + std::to_string(coloured) + " coloured pixels, expected >= " +
           std::to_string(kMinColouredPixels));
    }
  }
  if (failures == 0) std::printf("report_render_check: ok\n");
  return failures == 0 ? 0 : 1;
}
