// The validation's table and JSON (docs/validate-command.md, "Output").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_validation.h"

namespace cdpm {

std::string ValidationTable(const std::vector<ValidationCheck>& checks) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-44s %12s %-3s %-12s %-5s %s\n", "check", "value", "", "limit", "", "detail");
  out << line;
  for (const auto& c : checks) {
    const std::string unit = c.unit.empty() ? "" : " " + c.unit;
    std::snprintf(line, sizeof(line), "%-44s %12s %-3s %-12s %-5s %s\n", c.name.c_str(),
                  FormatSignificant(c.value, 4).c_str(), CheckRelationSymbol(c.relation),
                  (FormatSignificant(c.limit, 4) + unit).c_str(), c.passed ? "PASS" : "FAIL",
                  c.detail.c_str());
    out << line;
  }
  const auto failed = std::count_if(checks.begin(), checks.end(), [](const ValidationCheck& c) { return !c.passed; });
  out << (failed == 0 ? "all " + std::to_string(checks.size()) + " checks passed\n"
                      : std::to_string(failed) + " of " + std::to_string(checks.size()) + " checks FAILED\n");
  return out.str();
}

std::string ValidationJson(const std::vector<ValidationCheck>& checks,
                           const std::vector<std::string>& notes, double wall_time_s) {
  nlohmann::json rows = nlohmann::json::array();
  bool passed = !checks.empty();
  auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(FormatSignificant(v, 4));
  };
  for (const auto& c : checks) {
    passed = passed && c.passed;
    rows.push_back({{"name", c.name}, {"passed", c.passed}, {"value", number(c.value)},
                    {"limit", number(c.limit)}, {"relation", CheckRelationSymbol(c.relation)},
                    {"unit", c.unit}, {"detail", c.detail}});
  }
  nlohmann::json root = {{"passed", passed}, {"checks", rows}, {"notes", notes},
                         {"wall_time_s", wall_time_s}};
  return root.dump(2) + "\n";
}

}  // namespace cdpm
