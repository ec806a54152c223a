// Files the tool reads and writes.
//
// Input: every reader first checks that its path is a regular file, so that a FIFO, a
// device (/dev/zero) or a directory given as a file is refused at once instead of blocking
// or being read without end.
//
// Output: a file or a directory is written under a temporary name beside its final path and
// renamed onto it only when complete, so a failed command leaves nothing behind and an
// existing output is replaced whole (never mixed with a previous run's files).
#pragma once

#include <string>

namespace drogue {

// Throws InputError "PATH: no such file" or "PATH: not a regular file" (a directory, FIFO,
// device). `what` names the file's role in the message, e.g. "calibration file".
void CheckRegularFile(const std::string& path, const std::string& what);

// An output written under a temporary name and renamed onto `path` by Commit(). The
// temporary, in the same directory, is NAME.tmp-XXXXXX followed by NAME's extensions
// (calib.yaml -> calib.tmp-XXXXXX.yaml: writers that pick the format by the extension, like
// cv::FileStorage, still see it). It is created empty (a file, or a directory if
// `directory`, then after its missing parent directories); a temporary not committed is
// removed by the destructor. An existing device or FIFO (/dev/null) is written directly.
class AtomicOutput {
 public:
  // Throws InputError naming `path` if the temporary cannot be created.
  AtomicOutput(const std::string& path, bool directory);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  // Where to write.
  const std::string& temp_path() const { return temp_path_; }
  // Replaces `path` (an existing directory is removed whole) by the temporary. Throws
  // InputError naming `path` if that fails.
  void Commit();

 private:
  std::string path_, temp_path_;
  bool committed_ = false;
};

}  // namespace drogue
