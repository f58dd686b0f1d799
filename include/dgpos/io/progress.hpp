#pragma once
/// @file
/// Progress reporting. Numeric stages take a `ProgressFn` (fraction done in [0, 1]) and never
/// print; the CLI passes a ProgressBar that draws on stderr only when stderr is a TTY and
/// --quiet is not given.
#include <chrono>
#include <functional>
#include <string>

namespace dgpos {

using ProgressFn = std::function<void(double fraction)>;

class ProgressBar {
 public:
  /// `label` shown before the bar; `enabled` false draws nothing (e.g. --quiet).
  ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  void Update(double fraction);
  void Finish();
  /// A ProgressFn that updates this bar.
  ProgressFn fn() {
    return [this](double f) { Update(f); };
  }

 private:
  std::string label_;
  bool enabled_;
  int last_permille_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace dgpos
