#include "json/json_field.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <vector>

#include "cdpm/runtime/input_error.h"
#include "json/fault_injection.h"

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

namespace {

// Builds the DOM from nlohmann's SAX events, as nlohmann::json::parse does, and rejects a key
// given twice in one object (nlohmann keeps the last one silently, so a typo like
// `"ee_mass": -5, "ee_mass": 20` would load). It replaces parse() with a parser callback: that
// one (json_sax_dom_callback_parser, nlohmann 3.11) scans every entry of the enclosing container
// after each object ends, so an array of n objects, e.g. the waypoints of a trajectory, cost n²
// (10 000 waypoints: 9 s of CPU per run of the ASan fuzzer, now 1.1 s). Here each event is O(1)
// apart from the key lookup. A stack of the open containers, each with the keys seen so far;
// the path is assembled only for the message (deep nesting stays linear).
class DomBuilder final {
 public:
  using json = nlohmann::json;

  DomBuilder(json* root, const std::string& where) : root_(root), where_(where) {}

  bool null() { return Add(json(nullptr)); }
  bool boolean(bool value) { return Add(json(value)); }
  bool number_integer(json::number_integer_t value) { return Add(json(value)); }
  bool number_unsigned(json::number_unsigned_t value) { return Add(json(value)); }
  bool number_float(json::number_float_t value, const json::string_t&) { return Add(json(value)); }
  bool string(json::string_t& value) { return Add(json(std::move(value))); }
  bool binary(json::binary_t& value) { return Add(json(std::move(value))); }

  bool start_object(std::size_t) { return Open(json::value_t::object, false); }
  bool start_array(std::size_t) { return Open(json::value_t::array, true); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }

  bool key(json::string_t& key) {
    Frame& frame = stack_.back();
    if (!frame.keys.insert(key).second) {
      throw InputError(PathOfTop() + ": duplicate key " + json(key).dump());
    }
    frame.last_key = key;
    object_element_ = &(*frame.value)[key];
    return true;
  }

  // e.what() is one line: "[json.exception.parse_error.101] parse error at line 3, ...", or
  // "[json.exception.out_of_range.406] number overflow parsing '1e999'".
  [[noreturn]] bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    throw InputError(where_ + ": invalid JSON: " + e.what());
  }

 private:
  struct Frame {
    json* value = nullptr;
    bool array = false;
    std::size_t index = 0;  // arrays: the entry being read
    std::string last_key;   // objects: the key being read
    std::set<std::string> keys;
  };

  // Where the next value goes: the root, the end of the open array or the key just read. A
  // pointer into an array stays valid while it is the open container: nothing is appended to
  // its parent before it closes.
  json* Place(json value) {
    if (stack_.empty()) {
      *root_ = std::move(value);
      return root_;
    }
    Frame& top = stack_.back();
    if (top.array) {
      top.value->push_back(std::move(value));
      return &top.value->back();
    }
    *object_element_ = std::move(value);
    return object_element_;
  }

  bool Add(json value) {
    Place(std::move(value));
    EntryDone();
    return true;
  }

  bool Open(json::value_t type, bool array) {
    Frame frame;
    frame.value = Place(json(type));
    frame.array = array;
    stack_.push_back(std::move(frame));
    return true;
  }

  bool Close() {
    stack_.pop_back();
    EntryDone();
    return true;
  }

  void EntryDone() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
  }

  // The path of the innermost open object, e.g. "robot.json.cables[2]".
  std::string PathOfTop() const {
    std::string path = where_;
    for (std::size_t i = 0; i + 1 < stack_.size(); ++i) {
      path += stack_[i].array ? "[" + std::to_string(stack_[i].index) + "]" : "." + stack_[i].last_key;
    }
    return path;
  }

  json* root_;
  const std::string& where_;
  std::vector<Frame> stack_;
  json* object_element_ = nullptr;
};

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& where) {
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    throw InputError(where + ": not a text file (a NUL byte at offset " + std::to_string(nul) + ")");
  }
  nlohmann::json document;
  DomBuilder builder(&document, where);
  try {
    // strict: the whole text is one value (trailing text is a parse error, as with parse()).
    nlohmann::json::sax_parse(text, &builder, nlohmann::json::input_format_t::json, /*strict=*/true);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": invalid JSON: " + e.what());
  }
  return document;
}

namespace {

std::string ErrnoText(int error) { return std::strerror(error); }

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string BaseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Removes "<target>.tmp.<pid>" files of dead processes (a crash between the write and the rename).
void RemoveStaleTemporaries(const std::string& path) {
  const std::string directory = DirectoryOf(path);
  const std::string prefix = BaseName(path) + ".tmp.";
  DIR* dir = ::opendir(directory.c_str());
  if (dir == nullptr) return;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    ::unlink((directory + "/" + name).c_str());
  }
  ::closedir(dir);
}

}  // namespace

std::string ReadTextFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path + ": cannot open the file for reading");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw InputError(path + ": cannot stat the file (" + ErrnoText(errno) + ")");
  if (!S_ISREG(info.st_mode)) {
    throw InputError(path + ": " + FileKind(info.st_mode) + ", expected a regular file");
  }
  if (static_cast<unsigned long long>(info.st_size) > kMaxInputFileBytes) {
    throw InputError(path + ": " + std::to_string(info.st_size) +
                     " bytes, more than the input file limit of 64 MiB");
  }
  std::string contents;
  contents.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path + ": read error (" + ErrnoText(errno) + ")");
    if (n == 0) break;
    contents.append(buffer, static_cast<std::size_t>(n));
    if (contents.size() > kMaxInputFileBytes) {  // grew while being read
      throw InputError(path + ": more than the input file limit of 64 MiB");
    }
  }
  return contents;
}

void CheckOutputFile(const std::string& path) {
  if (path.empty()) throw InputError("output file: empty path");
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    if (!S_ISREG(info.st_mode)) {
      throw InputError(path + ": " + FileKind(info.st_mode) +
                       ", expected a regular file (refusing to replace it)");
    }
  } else if (errno != ENOENT) {
    throw InputError(path + ": cannot write (" + ErrnoText(errno) + ")");
  }
  const std::string directory = DirectoryOf(path);
  struct stat dir_info {};
  if (::stat(directory.c_str(), &dir_info) != 0) {
    throw InputError(path + ": cannot write in " + directory + " (" + ErrnoText(errno) + ")");
  }
  if (!S_ISDIR(dir_info.st_mode)) throw InputError(path + ": " + directory + " is not a directory");
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    throw InputError(path + ": cannot write in " + directory + " (" + ErrnoText(errno) + ")");
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  CheckOutputFile(path);
  RemoveStaleTemporaries(path);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  WriteFaultPoint();
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw InputError(path + ": cannot open a temporary file for writing (" + temporary + ": " +
                     ErrnoText(errno) + ")");
  }
  auto fail = [&](const std::string& what) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    throw InputError(path + ": " + what + " (" + ErrnoText(error) + ")");
  };
  std::size_t written = 0;
  while (written < contents.size()) {
    WriteFaultPoint();
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write error");
    written += static_cast<std::size_t>(n);
  }
  WriteFaultPoint();
  if (::fsync(fd) != 0) fail("cannot flush the file to disk");
  WriteFaultPoint();
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError(path + ": write error (" + ErrnoText(error) + ")");
  }
  WriteFaultPoint();
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError(path + ": cannot rename the temporary file into place (" + ErrnoText(error) + ")");
  }
  // The rename itself is durable only once the directory is.
  WriteFaultPoint();
  const int dir_fd = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    WriteFaultPoint();
    ::fsync(dir_fd);
    ::close(dir_fd);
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
