// A progress bar on standard error for long renders: drawn only when standard error is a
// terminal and the work has taken more than a second, redrawn five times a second, erased
// when done. The bar advances by stage (read, cull, order, write); within a stage it shows
// the stage's name and the elapsed time.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

namespace sightline {

class ProgressBar {
 public:
  // `enabled`: whether to draw at all (the caller asks isatty(2)).
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Stage `index` (from 0) of `count` has begun.
  void stage(const std::string& name, std::size_t index, std::size_t count);

 private:
  void run();
  void draw(double seconds);

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, drawn_ = false;
  std::string name_;
  std::size_t index_ = 0, count_ = 1;
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
};

}  // namespace sightline
