#include "drogue/util/file.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "drogue/util/error.h"

namespace drogue {
namespace fs = std::filesystem;

void CheckRegularFile(const std::string& path, const std::string& what) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  CheckInput(fs::exists(status), path + ": no such " + what);
  CheckInput(fs::is_regular_file(status), path + ": not a regular file (" + what + " expected)");
}

AtomicOutput::AtomicOutput(const std::string& path, bool directory) {
  fs::path target = fs::path(path).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();  // "out/" names "out"
  std::error_code error;
  if (fs::is_symlink(target, error)) target = fs::canonical(target, error);  // replace its target
  const fs::file_status status = fs::status(target, error);
  CheckInput(!fs::exists(status) || fs::is_directory(status) == directory,
             path + (directory ? ": exists and is not a directory" : ": is a directory"));
  path_ = target.string();
  if (fs::exists(status) && !directory && !fs::is_regular_file(status)) {
    // A device or FIFO (/dev/null, /dev/stdout) is written directly: nothing stays behind.
    temp_path_ = path_;
    committed_ = true;
    return;
  }
  if (directory && !target.parent_path().empty()) {
    fs::create_directories(target.parent_path(), error);
  }
  const std::string name = target.filename().string();
  // A file keeps its extensions, from the first dot after the name's first character
  // (".hidden" has none); a directory is NAME.tmp-XXXXXX.
  const std::size_t dot = directory ? std::string::npos : name.find('.', 1);
  const std::string suffix = dot == std::string::npos ? "" : name.substr(dot);
  const std::string pattern =
      (target.parent_path() / (name.substr(0, dot) + ".tmp-XXXXXX" + suffix)).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  bool created = false;
  // mkdtemp and mkstemps create the temporary private (0700, 0600); the output gets the
  // permissions of an ordinary new file or directory (0777 or 0666 less the umask).
  const mode_t umask_bits = umask(0);
  umask(umask_bits);
  if (directory) {
    created = mkdtemp(buffer.data()) != nullptr && chmod(buffer.data(), 0777 & ~umask_bits) == 0;
  } else {
    const int fd = mkstemps(buffer.data(), static_cast<int>(suffix.size()));
    created = fd >= 0 && fchmod(fd, 0666 & ~umask_bits) == 0 && close(fd) == 0;
  }
  CheckInput(created, path + ": cannot create the output (is its directory there and writable?)");
  temp_path_ = buffer.data();
}

AtomicOutput::~AtomicOutput() {
  if (committed_) return;
  std::error_code error;
  fs::remove_all(temp_path_, error);
}

void AtomicOutput::Commit() {
  if (temp_path_ == path_) return;
  std::error_code error;
  if (fs::is_directory(temp_path_)) fs::remove_all(path_, error);
  fs::rename(temp_path_, path_, error);
  CheckInput(!error, path_ + ": cannot write the output: " + error.message());
  committed_ = true;
}

}  // namespace drogue
