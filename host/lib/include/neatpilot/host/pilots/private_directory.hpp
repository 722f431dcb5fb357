// A directory of this process's own under the temporary directory (mode 0700, a fresh name),
// removed with everything in it when the object goes.
#pragma once

#include <filesystem>
#include <string>

namespace host {

class PrivateDirectory {
 public:
  /// Creates TMPDIR/<stem>-XXXXXX; throws std::runtime_error when it cannot.
  explicit PrivateDirectory(const std::string& stem);
  ~PrivateDirectory();
  PrivateDirectory(const PrivateDirectory&) = delete;
  PrivateDirectory& operator=(const PrivateDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace host
