// report.html: the lidar-on-camera overlay (overlay.png, written by LidarCameraOverlay), embedded.
#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {

std::string overlay_section(const RunReportInputs& inputs) {
  const std::string title = "Lidar points on a camera frame";
  std::string body;
  if (!inputs.overlay_present) {
    body += paragraph(std::string(kOverlayPngFile) +
                          " is absent: this run kept no camera frame and lidar scan to draw, so "
                          "there is no overlay.", "absent");
    return section("overlay", title, body);
  }
  if (!inputs.overlay_problem.empty()) {
    body += paragraph(inputs.overlay_problem, "problem");
    return section("overlay", title, body);
  }
  body += paragraph("One scan's points projected into the left camera image through the extrinsic "
                    "estimated at the end of the run (calibration.overlay_at_s picks the scan), coloured by range "
                    "(near red, far blue); edges of the "
                    "deck, crates and aircraft should meet their points.");
  body += "<img class=\"data\" alt=\"lidar points on a camera frame\" src=\"data:image/png;base64," +
          base64_encode(inputs.overlay_png) + "\">\n";
  return section("overlay", title, body);
}

}  // namespace deckloc::app::report
