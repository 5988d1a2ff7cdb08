#pragma once
// Reading JSON with errors that name the path, the value and the rule:
//   samples[7].K_T[2][1]: expected a finite number, got "abc"
// Internal to the project (target cdpm::json_internal): never included by a public header.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cdpm::detail {

// A short rendering of a JSON value for an error message (long values are cut).
std::string DescribeJson(const nlohmann::json& value);

// Parses text; a syntax error becomes InputError("<where>: invalid JSON: ..."), a key given twice
// in one object InputError("<where>.<path>: duplicate key \"k\"").
nlohmann::json ParseJsonText(const std::string& text, const std::string& where);

// Input files are at most this big (a schedule of thousands of samples is a few MiB).
constexpr unsigned long long kMaxInputFileBytes = 64ull << 20;  // 64 MiB

// Reads a whole regular file of at most kMaxInputFileBytes; InputError naming the path when it
// cannot be opened, is a directory, a device or a pipe, or is too big.
std::string ReadTextFile(const std::string& path);

// Throws InputError naming the path unless `path` can be written by WriteFileAtomically: it
// does not exist or is a regular file (never a device, a directory or a pipe), and its directory
// exists and is writable. Cheap: call it before a long computation.
void CheckOutputFile(const std::string& path);

// Writes to "<path>.tmp.<pid>", fsyncs it, renames it into place and fsyncs the directory, so a
// failure never leaves a half-written file nor destroys the old one. Checks the target first
// (CheckOutputFile) and removes stale "<path>.tmp.<pid>" files of processes no longer alive.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Formats a double with the shortest text that reads back to the same bits.
std::string ShortestDouble(double value);

class JsonField final {
 public:
  JsonField(const nlohmann::json& value, std::string path)
      : value_(&value), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& path() const { return path_; }

  // Objects.
  const JsonField& RequireObject() const;
  bool Has(const char* key) const;
  JsonField operator[](const char* key) const;  // a required field
  std::optional<JsonField> Optional(const char* key) const;

  // Arrays.
  std::size_t ArraySize() const;  // any length
  std::size_t ArraySize(std::size_t min_size) const;
  void RequireArraySize(std::size_t size) const;
  JsonField operator[](std::size_t index) const;

  // Scalars.
  double Number() const;  // a finite number
  double PositiveNumber() const;
  double NonNegativeNumber() const;
  int Integer(int min_value) const;
  bool Bool() const;
  std::string String() const;
  std::string OneOf(const std::vector<std::string>& choices) const;
  Eigen::VectorXd Vector(std::size_t size) const;  // `size` finite numbers

  // Throws InputError("<path>: expected <what>, got <value>").
  [[noreturn]] void FailExpected(const std::string& what) const;
  // Throws InputError("<path>: <message>").
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  const nlohmann::json* value_;
  std::string path_;
};

}  // namespace cdpm::detail
