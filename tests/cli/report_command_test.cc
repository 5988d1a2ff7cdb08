// `cdpm-design report` end to end on the embedded default, shortened to 2 s of the circle (the
// full 10 s runs in `make demo`): the page and the summary are written and hold every part.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ReportCommand, WritesTheStudyPageAndSummary) {
  const std::string binary = std::string(CDPM_BINARY_DIR) + "/bin/cdpm-design";
  ASSERT_TRUE(std::filesystem::exists(binary)) << binary << " is missing: build cdpm-design first";
  const std::string dir = testing::TempDir() + "/report_command_test";
  std::filesystem::remove_all(dir);
  const std::string log = testing::TempDir() + "/report_command_test.log";
  const int status = std::system((binary + " report --duration 2 --scenario-duration 0.5 --smooth-start-samples 4 --examples none --out " + dir + " > " + log + " 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Slurp(log);
  EXPECT_NE(Slurp(log).find("report: " + dir + "/index.html"), std::string::npos) << Slurp(log);

  const std::string html = Slurp(dir + "/index.html");
  for (const char* part : {"Fig 7:", "Fig 8:", "Fig 9:", "Fig 10:", "Fig 11:", "Min EE damping",
                           "Validation of our schedule", "40 x 30 x 10 m", "36.90", "no control (sag IK)",
                           "our schedule (min-vibration, rate, sag IK)", "seed&#39;s controller (length, massless IK)"}) {
    EXPECT_NE(html.find(part), std::string::npos) << part;
  }
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir + "/summary.json"));
  for (const char* run : {"uncontrolled_seed_setup", "paper", "uncontrolled_ours", "ours"}) {
    ASSERT_TRUE(j["runs"].contains(run)) << run;
    // Every run really ran: a 2 s run of a moving EE has a non-zero error on every axis.
    for (int a = 0; a < 3; ++a) EXPECT_GT(j["runs"][run]["ee_error_max_mm"][a].get<double>(), 0.0) << run;
  }
  EXPECT_TRUE(j["validation"].contains("passed"));
  // The scenarios (shortened to 0.5 s windows): every scenario, no control first, our schedule ran.
  EXPECT_NE(html.find("Disturbance scenarios"), std::string::npos);
  EXPECT_NE(html.find("Per-mode limit chart"), std::string::npos);
  const auto& scenarios = j["scenarios"]["scenarios"];
  for (const char* key : {"start_at_rest", "smooth_start", "hammer_hold_x", "hammer_hold_y", "hammer_hold_z",
                          "hammer_circle_x", "hammer_circle_y", "hammer_circle_z", "payload_hold", "gust_hold"}) {
    ASSERT_TRUE(scenarios.contains(key)) << key;
    const auto& rows = scenarios[key]["rows"];
    EXPECT_EQ(rows[0]["controller"], "none") << key;
    for (const auto& row : rows) {
      if (row["controller"] == "paper" || row["controller"] == "max_damping") {
        EXPECT_TRUE(row["ran"].get<bool>()) << key << " " << row["controller"] << ": " << row["note"];
      }
      // The stored min-vibration schedule's column: every scenario but the smooth start, which it
      // has no schedule for (the row says so).
      if (row["controller"] == "min_vibration") {
        EXPECT_EQ(row["ran"].get<bool>(), std::string(key) != "smooth_start") << key << ": " << row["note"];
      }
    }
  }
  EXPECT_EQ(scenarios["hammer_hold_y"]["rows"].back()["controller"], "lqr");
  int vibration_rows = 0;
  for (const auto& [key, scenario] : scenarios.items()) {
    for (const auto& row : scenario["rows"]) vibration_rows += row["controller"] == "min_vibration";
  }
  EXPECT_EQ(vibration_rows, 10);
}

}  // namespace
