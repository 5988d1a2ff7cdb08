#pragma once
// The report's scenario sections (docs/report-command.md "Scenarios"): the scenario tables, the
// plots of the caused vibration and the EE error, their PSDs, and the per-mode limit chart.
#include "cdpm/design/html_document.h"
#include "cdpm/design/scenario_study.h"

namespace cdpm::detail {

// Appends the sections to `doc`; nothing when the study is empty.
void RenderScenarioSections(HtmlDocument* doc, const ScenarioStudy& study);

}  // namespace cdpm::detail
