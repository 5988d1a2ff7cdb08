// PrettyJson (schedule_pretty_json.h): the layout both schedule writers share.
#include "schedule_pretty_json.h"

#include <algorithm>

namespace cdpm::detail {

std::string PrettyJson(const nlohmann::ordered_json& value, int indent) {
  using OrderedJson = nlohmann::ordered_json;
  const std::string pad(indent + 2, ' '), close(indent, ' ');
  if (value.is_object() && !value.empty()) {
    std::string text = "{\n";
    std::size_t i = 0;
    for (const auto& item : value.items()) {
      text += pad + OrderedJson(item.key()).dump() + ": " + PrettyJson(item.value(), indent + 2);
      text += ++i < value.size() ? ",\n" : "\n";
    }
    return text + close + "}";
  }
  const bool has_objects =
      value.is_array() && std::any_of(value.begin(), value.end(), [](const OrderedJson& e) { return e.is_object(); });
  if (!has_objects) return value.dump();
  std::string text = "[\n";
  for (std::size_t i = 0; i < value.size(); ++i) {
    text += pad + value[i].dump() + (i + 1 < value.size() ? ",\n" : "\n");
  }
  return text + close + "]";
}

}  // namespace cdpm::detail
