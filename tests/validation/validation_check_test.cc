// The relation a check holds its value to: one enum, one symbol, the same in the table and the
// JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "cdpm/design/schedule_validation.h"

namespace cdpm {
namespace {

struct Case {
  CheckRelation relation;
  const char* symbol;
  bool below, equal, above;  // holds for value < limit, value == limit, value > limit
};
const Case kCases[] = {
    {CheckRelation::kLess, "<", true, false, false},
    {CheckRelation::kLessEqual, "<=", true, true, false},
    {CheckRelation::kGreaterEqual, ">=", false, true, true},
    {CheckRelation::kGreater, ">", false, false, true},
    {CheckRelation::kEqual, "==", false, true, false},
};

TEST(CheckRelation, SymbolAndTruthTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Case& c : kCases) {
    EXPECT_STREQ(CheckRelationSymbol(c.relation), c.symbol);
    EXPECT_EQ(RelationHolds(c.relation, 1.0, 2.0), c.below) << c.symbol;
    EXPECT_EQ(RelationHolds(c.relation, 2.0, 2.0), c.equal) << c.symbol;
    EXPECT_EQ(RelationHolds(c.relation, 3.0, 2.0), c.above) << c.symbol;
    EXPECT_FALSE(RelationHolds(c.relation, nan, 2.0)) << c.symbol;  // a NaN never passes
    EXPECT_FALSE(RelationHolds(c.relation, 2.0, nan)) << c.symbol;
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(RelationHolds(CheckRelation::kLess, inf, 0.0));  // a failed point's abscissa
  EXPECT_FALSE(RelationHolds(CheckRelation::kGreaterEqual, -inf, 0.7));
}

TEST(CheckRelation, TableAndJsonShowTheSymbol) {
  std::vector<ValidationCheck> checks;
  for (const Case& c : kCases) {
    checks.push_back({std::string("check_") + c.symbol, true, 1.5, 2.25, c.relation, "m", "somewhere"});
  }
  checks.back().value = std::numeric_limits<double>::infinity();
  checks.back().passed = false;

  const std::string table = ValidationTable(checks);
  std::size_t at = 0;
  for (const Case& c : kCases) {
    const std::string row = std::string("check_") + c.symbol + " ";  // the name column
    at = table.find(row, at);
    ASSERT_NE(at, std::string::npos) << row << "\n" << table;
    const std::string line = table.substr(at, table.find('\n', at) - at);
    // name, value, relation, limit with its unit (table columns of docs/validate-command.md).
    const std::string symbol_column = " " + std::string(c.symbol) + (std::string(c.symbol).size() == 1 ? "   " : "  ");
    EXPECT_NE(line.find(symbol_column + "2.25 m"), std::string::npos) << line;
  }
  EXPECT_NE(table.find("1 of 5 checks FAILED"), std::string::npos) << table;

  const nlohmann::json json = nlohmann::json::parse(ValidationJson(checks, {"a note"}, 1.0));
  ASSERT_EQ(json["checks"].size(), std::size(kCases));
  for (std::size_t k = 0; k < std::size(kCases); ++k) {
    EXPECT_EQ(json["checks"][k]["relation"], kCases[k].symbol);
    EXPECT_EQ(json["checks"][k]["limit"].get<double>(), 2.25);
  }
  EXPECT_EQ(json["checks"][4]["value"], "inf");  // non-finite values are written as strings
  EXPECT_FALSE(json["passed"].get<bool>());
}

}  // namespace
}  // namespace cdpm
