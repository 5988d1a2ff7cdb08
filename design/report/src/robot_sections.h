#pragma once
// The report's sections for the example robots beyond the seed (robot_study.h): one per robot.
#include <vector>

#include <nlohmann/json.hpp>

#include "cdpm/design/html_document.h"
#include "cdpm/design/robot_study.h"

namespace cdpm::detail {

// A heading per robot: the set-up, min EE ζ and σ along the trajectory (at and between samples),
// the residual vibration with and without control, and the validation's verdicts.
void RenderRobotSections(const std::vector<RobotStudy>& robots, int plot_width, HtmlDocument* doc);

// Per robot: name, schedule, targets, worst ζ and σ of the scan, residual RMS with and without
// control and their reductions [%], the validation's verdict and failed checks, or the error.
nlohmann::json RobotSectionsJson(const std::vector<RobotStudy>& robots);

}  // namespace cdpm::detail
