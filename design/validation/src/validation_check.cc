#include "validation_check.h"

#include <cmath>

#include "cdpm/design/number_format.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

const char* CheckRelationSymbol(CheckRelation relation) {
  switch (relation) {
    case CheckRelation::kLess: return "<";
    case CheckRelation::kLessEqual: return "<=";
    case CheckRelation::kGreaterEqual: return ">=";
    case CheckRelation::kGreater: return ">";
    case CheckRelation::kEqual: return "==";
  }
  CDPM_DEMAND(false);
  return "";
}

bool RelationHolds(CheckRelation relation, double value, double limit) {
  if (std::isnan(value) || std::isnan(limit)) return false;
  switch (relation) {
    case CheckRelation::kLess: return value < limit;
    case CheckRelation::kLessEqual: return value <= limit;
    case CheckRelation::kGreaterEqual: return value >= limit;
    case CheckRelation::kGreater: return value > limit;
    case CheckRelation::kEqual: return value == limit;
  }
  CDPM_DEMAND(false);
  return false;
}

namespace detail {

ValidationCheck MakeCheck(std::string name, double value, CheckRelation relation, double limit,
                          std::string unit, std::string detail) {
  return ValidationCheck{std::move(name), RelationHolds(relation, value, limit), value, limit,
                         relation, std::move(unit), std::move(detail)};
}

std::string AtS(double s) { return "at s = " + FormatSignificant(s, 4) + " s"; }

}  // namespace detail
}  // namespace cdpm
