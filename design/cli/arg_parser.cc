#include "arg_parser.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "cdpm/runtime/input_error.h"

namespace cdpm::cli {

ArgParser::ArgParser(std::string command, std::string description)
    : command_(std::move(command)), description_(std::move(description)) {}

void ArgParser::AddOption(const std::string& name, const std::string& value_name,
                          const std::string& help, std::optional<std::string> default_value) {
  order_.push_back(name);
  specs_[name] = Spec{value_name, help, std::move(default_value)};
}

void ArgParser::AddFlag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, std::nullopt};
}

bool ArgParser::Parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(Usage().c_str(), stdout);
      return false;
    }
    if (arg.rfind("--", 0) != 0) {
      throw InputError(command_ + ": unexpected argument '" + arg + "' (see --help)");
    }
    std::optional<std::string> inline_value;
    if (const auto eq = arg.find('='); eq != std::string::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const std::string name = arg.substr(2);
    const auto spec = specs_.find(name);
    if (spec == specs_.end()) {
      throw InputError(command_ + ": unknown option --" + name + " (see --help)");
    }
    if (spec->second.value_name.empty()) {
      if (inline_value) throw InputError(command_ + ": --" + name + " takes no value");
      values_[name] = "true";
    } else if (inline_value) {
      values_[name] = *inline_value;
    } else {
      if (i + 1 >= args.size()) {
        throw InputError(command_ + ": --" + name + " needs a value (" + spec->second.value_name + ")");
      }
      values_[name] = args[++i];
    }
  }
  return true;
}

bool ArgParser::Has(const std::string& name) const {
  return values_.count(name) > 0 || (specs_.count(name) && specs_.at(name).default_value);
}

bool ArgParser::Flag(const std::string& name) const { return values_.count(name) > 0; }

std::string ArgParser::String(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second;
  const auto spec = specs_.find(name);
  if (spec != specs_.end() && spec->second.default_value) return *spec->second.default_value;
  throw InputError(command_ + ": --" + name + " is required (see --help)");
}

std::string ArgParser::Choice(const std::string& name, const std::vector<std::string>& choices) const {
  const std::string value = String(name);
  std::string list;
  for (const auto& c : choices) {
    if (c == value) return value;
    list += (list.empty() ? "" : "|") + c;
  }
  throw InputError(command_ + ": --" + name + " " + value + ": expected one of " + list);
}

double ArgParser::Number(const std::string& name) const {
  const std::string text = String(name);
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(x)) {
    throw InputError(command_ + ": --" + name + " " + text + ": expected a finite number");
  }
  return x;
}

int ArgParser::Integer(const std::string& name, int min_value) const {
  const std::string text = String(name);
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || x < min_value || x > 1000000000L) {
    throw InputError(command_ + ": --" + name + " " + text + ": expected an integer >= " +
                     std::to_string(min_value));
  }
  return static_cast<int>(x);
}

Eigen::VectorXd ArgParser::Numbers(const std::string& name, int size) const {
  const std::string text = String(name);
  Eigen::VectorXd v(size);
  std::stringstream in(text);
  std::string item;
  int count = 0;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x) || count >= size) {
      count = -1;
      break;
    }
    v[count++] = x;
  }
  if (count != size) {
    throw InputError(command_ + ": --" + name + " " + text + ": expected " + std::to_string(size) +
                     " comma-separated numbers");
  }
  return v;
}

std::string ArgParser::Usage() const {
  std::ostringstream out;
  out << "usage: cdpm-design " << command_ << " [options]\n\n" << description_ << "\n\noptions:\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.value_name.empty() ? "" : " " + s.value_name);
    if (left.size() < 28) left.resize(28, ' ');
    out << left << " " << s.help;
    if (s.default_value) out << " (default: " << *s.default_value << ")";
    out << "\n";
  }
  out << "  --help                       this text\n";
  return out.str();
}

}  // namespace cdpm::cli
