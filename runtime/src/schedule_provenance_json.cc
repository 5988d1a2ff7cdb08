// ParseProvenance (schedule_provenance_json.h): the provenance object both schedule readers share.
#include "schedule_provenance_json.h"

namespace cdpm::detail {

ScheduleProvenance ParseProvenance(const JsonField& f) {
  f.RequireObject();
  ScheduleProvenance p;
  if (auto goal = f.Optional("goal")) p.goal = goal->String();
  if (auto solver = f.Optional("solver")) p.solver = solver->String();
  if (auto version = f.Optional("tool_version")) p.tool_version = version->String();
  if (auto date = f.Optional("date")) p.date = date->String();
  if (auto damping = f.Optional("structural_damping")) {
    damping->RequireObject();
    if (auto alpha = damping->Optional("alpha")) p.structural_alpha = alpha->NonNegativeNumber();
    if (auto beta = damping->Optional("beta")) p.structural_beta = beta->NonNegativeNumber();
  }
  if (auto elements = f.Optional("elements_per_cable")) p.elements_per_cable = elements->Integer(0);
  if (auto extras = f.Optional("extras")) {
    extras->RequireObject();
    for (const auto& item : extras->json().items()) {
      p.extras[item.key()] = JsonField(item.value(), extras->path() + "." + item.key()).String();
    }
  }
  return p;
}

}  // namespace cdpm::detail
