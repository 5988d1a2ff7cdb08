#pragma once
// `cdpm-design validate --schedule schedules/<file> --json` on a stored schedule that fails some
// checks it cannot pass: every other check must pass, each printed with its value and limit.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli/run_cdpm_design.h"

namespace cdpm::testing {

// Returns the command's JSON report.
inline nlohmann::json ExpectEveryCheckButTheNamed(const std::string& schedule_file,
                                                  const std::set<std::string>& cannot) {
  const std::string file = std::string(CDPM_SOURCE_DIR) + "/schedules/" + schedule_file;
  const CommandRun r = RunCdpmDesign("validate --schedule " + file + " --json");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j.at("checks").size(), 20u);
  for (const auto& c : j["checks"]) {
    const std::string name = c.at("name");
    std::printf("%s %s: %.4g (limit %.4g)\n", c.at("passed").get<bool>() ? "pass" : "FAIL", name.c_str(),
                c.at("value").get<double>(), c.at("limit").get<double>());
    if (cannot.count(name) == 0) {
      EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    }
  }
  return j;
}

}  // namespace cdpm::testing
