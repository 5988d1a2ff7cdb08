#pragma once
#include <stdexcept>
#include <string>

namespace cdpm {

// Bad input at a boundary (a file, a flag, a JSON field). The message is one line a user can act
// on, naming what is wrong and where; the CLI prints it and exits non-zero.
class InputError final : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cdpm
