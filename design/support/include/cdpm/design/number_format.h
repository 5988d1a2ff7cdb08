#pragma once
// The one number formatter of the design tools: messages, tables, reports. Output bytes matter
// (tests compare messages and reports), so each style is a fixed printf or to_chars rule.
#include <Eigen/Core>
#include <string>

namespace cdpm {

// "%.*f": a fixed number of decimals, e.g. FormatFixed(145.3275, 3) = "145.328".
std::string FormatFixed(double value, int decimals);
// "%.*g": `digits` significant digits, e.g. FormatSignificant(7.6e-3, 3) = "0.0076".
std::string FormatSignificant(double value, int digits);
// The shortest text that reads back to the same double (std::to_chars), e.g. "0.1", "1e-05".
std::string FormatShortest(double value);
// "(x, y, z)" with `digits` significant digits per coordinate.
std::string FormatVector3(const Eigen::Vector3d& v, int digits = 6);

}  // namespace cdpm
