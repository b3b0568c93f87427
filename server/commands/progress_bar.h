// progress_bar.h — a one-line terminal progress indicator for long offline runs. Updates are
// throttled to ~10 per second; not thread-safe (call from one thread).
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace graspd::commands {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::ostream& out) : label_(std::move(label)), out_(out) {}
  void update(std::size_t done, std::size_t total);
  void finish();  // clears the line

 private:
  std::string label_;
  std::ostream& out_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace graspd::commands
