#include "progress.hpp"

#include <cstdio>

namespace sightline {

ProgressBar::ProgressBar(bool enabled) : start_(std::chrono::steady_clock::now()) {
  if (enabled) thread_ = std::thread([this] { run(); });
}

ProgressBar::~ProgressBar() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (drawn_) std::fprintf(stderr, "\r\033[K"), std::fflush(stderr);
}

void ProgressBar::stage(const std::string& name, std::size_t index, std::size_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  name_ = name, index_ = index, count_ = count ? count : 1;
}

void ProgressBar::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(200));
    if (stop_) break;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (seconds > 1.0) draw(seconds);
  }
}

void ProgressBar::draw(double seconds) {
  constexpr int width = 24;
  const int filled = static_cast<int>(width * index_ / count_);
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < width) bar += '>', bar += std::string(static_cast<std::size_t>(width - filled - 1), ' ');
  std::fprintf(stderr, "\r\033[Ksightline render [%s] %zu/%zu %s  %.1f s", bar.c_str(), index_ + 1, count_, name_.c_str(), seconds);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace sightline
