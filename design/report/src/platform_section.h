#pragma once
// The rigid-platform part of an example robot's section (platform_study.h; issue 14 §6): the modes
// at a pose, the schedule's figures per sample, the runs' position and orientation errors.
#include <string>

#include <nlohmann/json.hpp>

#include "cdpm/design/html_document.h"
#include "cdpm/design/platform_study.h"

namespace cdpm::detail {

void RenderPlatformSection(const PlatformStudy& study, const std::string& robot, double participation_min,
                           HtmlDocument* doc);

// summary.json's robots[i].platform: the same figures as numbers.
nlohmann::json PlatformSectionJson(const PlatformStudy& study);

}  // namespace cdpm::detail
