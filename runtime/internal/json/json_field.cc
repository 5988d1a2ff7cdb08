#include "json/json_field.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cdpm/runtime/input_error.h"

namespace cdpm::detail {

namespace {

// The compact dump() text, but only its first `limit` characters or so: the recursion stops
// with the budget, so a deeply nested value cannot exhaust the stack.
void RenderPrefix(const nlohmann::json& value, std::size_t limit, std::string* out) {
  if (out->size() > limit) return;
  if (value.is_array()) {
    *out += '[';
    bool first = true;
    for (const auto& element : value) {
      if (out->size() > limit) return;
      if (!first) *out += ',';
      first = false;
      RenderPrefix(element, limit, out);
    }
    *out += ']';
  } else if (value.is_object()) {
    *out += '{';
    bool first = true;
    for (const auto& item : value.items()) {
      if (out->size() > limit) return;
      if (!first) *out += ',';
      first = false;
      *out += nlohmann::json(item.key()).dump() + ':';
      RenderPrefix(item.value(), limit, out);
    }
    *out += '}';
  } else {
    *out += value.dump();
  }
}

}  // namespace

std::string DescribeJson(const nlohmann::json& value) {
  constexpr std::size_t kMaxLength = 40;
  std::string text;
  if (value.is_discarded()) {
    text = "nothing";
  } else {
    RenderPrefix(value, kMaxLength, &text);
  }
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength) + "...";
  if (value.is_array()) text = "an array " + text;
  if (value.is_object()) text = "an object " + text;
  return text;
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // e.what() is one line: "[json.exception.parse_error.101] parse error at line 3, ...", or
    // "[json.exception.out_of_range.406] number overflow parsing '1e999'".
    throw InputError(where + ": invalid JSON: " + e.what());
  }
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file for reading");
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return contents.str();
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open a temporary file for writing (" + temporary + ")");
    out << contents;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError(path + ": write error");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot rename the temporary file into place");
  }
}

std::string ShortestDouble(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

const JsonField& JsonField::RequireObject() const {
  if (!value_->is_object()) FailExpected("an object");
  return *this;
}

bool JsonField::Has(const char* key) const {
  RequireObject();
  return value_->contains(key);
}

JsonField JsonField::operator[](const char* key) const {
  RequireObject();
  const auto it = value_->find(key);
  if (it == value_->end()) Fail(std::string("missing field '") + key + "'");
  return JsonField(*it, path_ + "." + key);
}

std::optional<JsonField> JsonField::Optional(const char* key) const {
  RequireObject();
  const auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonField(*it, path_ + "." + key);
}

std::size_t JsonField::ArraySize() const {
  if (!value_->is_array()) FailExpected("an array");
  return value_->size();
}

std::size_t JsonField::ArraySize(std::size_t min_size) const {
  const std::size_t size = ArraySize();
  if (size < min_size) {
    FailExpected("an array of at least " + std::to_string(min_size) + " entries");
  }
  return size;
}

void JsonField::RequireArraySize(std::size_t size) const {
  if (!value_->is_array() || value_->size() != size) {
    FailExpected("an array of " + std::to_string(size) + " entries");
  }
}

JsonField JsonField::operator[](std::size_t index) const {
  ArraySize();
  if (index >= value_->size()) Fail("missing entry " + std::to_string(index));
  return JsonField((*value_)[index], path_ + "[" + std::to_string(index) + "]");
}

double JsonField::Number() const {
  if (!value_->is_number() || !std::isfinite(value_->get<double>())) FailExpected("a finite number");
  return value_->get<double>();
}

double JsonField::PositiveNumber() const {
  if (!value_->is_number() || !(value_->get<double>() > 0.0) ||
      !std::isfinite(value_->get<double>())) {
    FailExpected("a positive number");
  }
  return value_->get<double>();
}

double JsonField::NonNegativeNumber() const {
  if (!value_->is_number() || !(value_->get<double>() >= 0.0) ||
      !std::isfinite(value_->get<double>())) {
    FailExpected("a non-negative number");
  }
  return value_->get<double>();
}

int JsonField::Integer(int min_value) const {
  const std::string rule = "an integer >= " + std::to_string(min_value);
  if (!value_->is_number_integer()) {
    // 5.0 is accepted as 5; 5.5 is not.
    if (!value_->is_number_float()) FailExpected(rule);
    const double x = value_->get<double>();
    if (!std::isfinite(x) || std::floor(x) != x || std::fabs(x) > 1e9) FailExpected(rule);
  }
  const double x = value_->get<double>();
  if (x < min_value || x > 1e9) FailExpected(rule);
  return static_cast<int>(x);
}

bool JsonField::Bool() const {
  if (!value_->is_boolean()) FailExpected("true or false");
  return value_->get<bool>();
}

std::string JsonField::String() const {
  if (!value_->is_string()) FailExpected("a string");
  return value_->get<std::string>();
}

std::string JsonField::OneOf(const std::vector<std::string>& choices) const {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : " | \"") + c + "\"";
  if (!value_->is_string()) FailExpected("one of " + list);
  const std::string s = value_->get<std::string>();
  for (const auto& c : choices) {
    if (s == c) return s;
  }
  FailExpected("one of " + list);
}

Eigen::VectorXd JsonField::Vector(std::size_t size) const {
  RequireArraySize(size);
  Eigen::VectorXd v(static_cast<Eigen::Index>(size));
  for (std::size_t i = 0; i < size; ++i) v[static_cast<Eigen::Index>(i)] = (*this)[i].Number();
  return v;
}

void JsonField::FailExpected(const std::string& what) const {
  throw InputError(path_ + ": expected " + what + ", got " + DescribeJson(*value_));
}

void JsonField::Fail(const std::string& message) const { throw InputError(path_ + ": " + message); }

}  // namespace cdpm::detail
