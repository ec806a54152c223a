#include "drogue/util/progress.h"

#include <unistd.h>

#include <algorithm>

namespace drogue {

Progress::Progress(std::string label, int total, std::FILE* stream)
    : label_(std::move(label)),
      total_(total),
      stream_(stream),
      is_terminal_(isatty(fileno(stream)) != 0) {}

Progress::~Progress() { Finish(); }

void Progress::Update(int done) {
  if (total_ <= 0 || finished_) return;
  done = std::clamp(done, 0, total_);
  const double fraction = static_cast<double>(done) / total_;
  const double elapsed_s = timer_.ElapsedMs() / 1000.0;
  const double eta_s = done > 0 ? elapsed_s * (total_ - done) / done : 0.0;
  if (is_terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stream_, "\r%s [%s%s] %d/%d %.1fs eta %.1fs", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                 done, total_, elapsed_s, eta_s);
  } else {
    const int decile = static_cast<int>(fraction * 10);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stream_, "%s %d/%d %.1fs\n", label_.c_str(), done, total_, elapsed_s);
  }
  std::fflush(stream_);
}

void Progress::Note(const std::string& line) {
  std::fprintf(stream_, "%s%s: %s\n", is_terminal_ ? "\r\033[K" : "", label_.c_str(), line.c_str());
  std::fflush(stream_);
}

void Progress::Finish() {
  if (finished_ || total_ <= 0) return;
  finished_ = true;
  if (is_terminal_) std::fprintf(stream_, "\n");
  std::fflush(stream_);
}

}  // namespace drogue
