#pragma once
// A row of the validation table, formed in one place for every part of the validation.
#include <string>

#include "cdpm/design/schedule_validation.h"

namespace cdpm::detail {

// passed = RelationHolds(relation, value, limit).
ValidationCheck MakeCheck(std::string name, double value, CheckRelation relation, double limit,
                          std::string unit, std::string detail = "");

// "at s = <s> s", with the table's 4 significant digits.
std::string AtS(double s);

}  // namespace cdpm::detail
