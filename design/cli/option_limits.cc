#include "option_limits.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm::cli {

void CheckOutputDirectory(const std::string& directory, const std::string& flag) {
  const std::string where = "--" + flag + " " + directory;
  if (directory.empty()) throw InputError("--" + flag + ": empty path");
  struct stat info {};
  if (::stat(directory.c_str(), &info) == 0) {
    if (!S_ISDIR(info.st_mode)) throw InputError(where + ": exists and is not a directory");
    if (::access(directory.c_str(), W_OK | X_OK) != 0) {
      throw InputError(where + ": cannot write in the directory (" + std::strerror(errno) + ")");
    }
    return;
  }
  if (errno != ENOENT) throw InputError(where + ": " + std::strerror(errno));
  // Created by the command: the nearest existing ancestor must be a writable directory.
  std::string parent = directory;
  while (!parent.empty() && parent.back() == '/') parent.pop_back();
  for (;;) {
    const auto slash = parent.find_last_of('/');
    parent = slash == std::string::npos ? "." : slash == 0 ? "/" : parent.substr(0, slash);
    if (::stat(parent.c_str(), &info) == 0) break;
    if (errno != ENOENT || parent == "." || parent == "/") {
      throw InputError(where + ": cannot create the directory in " + parent + " (" + std::strerror(errno) + ")");
    }
  }
  if (!S_ISDIR(info.st_mode)) throw InputError(where + ": " + parent + " is not a directory");
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    throw InputError(where + ": cannot create the directory in " + parent + " (" + std::strerror(errno) + ")");
  }
}

void CheckOutputFilePath(const std::string& path, const std::string& flag) {
  if (path.empty()) throw InputError("--" + flag + ": empty path");
  try {
    detail::CheckOutputFile(path);
  } catch (const InputError& e) {
    throw InputError("--" + flag + " " + e.what());
  }
}

void ValidateNamingFlags(const std::string& command, const std::function<void()>& validate,
                         const std::map<std::string, std::string>& flags) {
  try {
    validate();
  } catch (const InputError& e) {
    const std::string message = e.what();
    const auto equals = message.find(" = ");
    if (equals != std::string::npos) {
      const auto it = flags.find(message.substr(0, equals));
      if (it != flags.end()) {
        throw InputError(command + ": --" + it->second + " " + message.substr(equals + 3));
      }
    }
    throw;
  }
}

}  // namespace cdpm::cli
