#include "dgpos/io/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace dgpos {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(double f) {
  if (!enabled_ || finished_) return;
  f = f < 0 ? 0 : (f > 1 ? 1 : f);
  const int pm = static_cast<int>(f * 1000);
  const auto now = std::chrono::steady_clock::now();
  if (pm == last_permille_ || (now - last_draw_ < std::chrono::milliseconds(100) && pm < 1000)) return;
  last_permille_ = pm;
  last_draw_ = now;
  const int width = 30, filled = static_cast<int>(f * width);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '.');
  const double el = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%-14s [%s] %5.1f%%  %6.1f s", label_.c_str(), bar.c_str(), f * 100.0, el);
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (!enabled_ || finished_) return;
  Update(1.0);
  std::fprintf(stderr, "\n");
  finished_ = true;
}

}  // namespace dgpos
