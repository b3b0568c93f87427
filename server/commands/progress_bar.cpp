// progress_bar.cpp — carriage-return progress line on a terminal.
#include "server/commands/progress_bar.h"

namespace graspd::commands {

void ProgressBar::update(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100) && done < total) return;
  last_ = now;
  drawn_ = true;
  const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  out_ << '\r' << label_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(kWidth - filled), ' ') << "] "
       << static_cast<int>(fraction * 100.0) << "% (" << done << '/' << total << ')' << std::flush;
}

void ProgressBar::finish() {
  if (drawn_) out_ << '\r' << std::string(label_.size() + 60, ' ') << '\r' << std::flush;
}

}  // namespace graspd::commands
