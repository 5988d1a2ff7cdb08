#include "cdpm/design/number_format.h"

#include <charconv>
#include <cstdio>

namespace cdpm {

std::string FormatFixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string FormatSignificant(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string FormatShortest(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string FormatVector3(const Eigen::Vector3d& v, int digits) {
  return "(" + FormatSignificant(v.x(), digits) + ", " + FormatSignificant(v.y(), digits) + ", " +
         FormatSignificant(v.z(), digits) + ")";
}

}  // namespace cdpm
