#include "known_keys.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace cdpm::detail {
namespace {

// Levenshtein distance, for "did you mean" on a misspelt key.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

void RejectKeysNotIn(const JsonField& field, const std::vector<std::string>& known) {
  field.RequireObject();
  for (const auto& item : field.json().items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    // A hostile key may be long: the distance is quadratic in its length, so cut it first.
    const std::string key = item.key().substr(0, 64);
    std::string message = "unknown key " + DescribeJson(nlohmann::json(item.key()));
    std::string best;
    std::size_t best_distance = std::string::npos;
    for (const std::string& k : known) {
      const std::size_t d = EditDistance(key, k);
      if (d < best_distance) best_distance = d, best = k;
    }
    if (best_distance <= std::max<std::size_t>(2, best.size() / 3)) {
      message += " (did you mean \"" + best + "\"?)";
    } else {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      message += " (known keys: " + list + ")";
    }
    field.Fail(message);
  }
}

}  // namespace cdpm::detail
