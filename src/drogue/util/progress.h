// A progress line on stderr for long work (rendering, sequences, training).
//
// On a terminal it redraws one line with a bar; otherwise it prints a plain line at most
// every 10% so that logs stay short. Prints nothing when `total` is 0.
#pragma once

#include <cstdio>
#include <string>

#include "drogue/util/timer.h"

namespace drogue {

class Progress {
 public:
  Progress(std::string label, int total, std::FILE* stream = stderr);
  ~Progress();
  // Reports that `done` of `total` items are finished.
  void Update(int done);
  // Prints `line` on its own line (clearing a terminal's bar first; the next Update redraws it).
  void Note(const std::string& line);
  // Finishes the line (called by the destructor if not before).
  void Finish();

 private:
  std::string label_;
  int total_;
  std::FILE* stream_;
  bool is_terminal_;
  int last_decile_ = -1;
  bool finished_ = false;
  Timer timer_;
};

}  // namespace drogue
