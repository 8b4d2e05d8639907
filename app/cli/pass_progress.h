#pragma once
// A long pass's progress on the terminal, and Ctrl-C, between its chunks (exec/chunked_work.h):
// for `strata render`, `reference` and `batch`. On a TTY one line rewritten in place (node,
// fraction, time left); otherwise a plain line at each tenth. Passes shorter than a second
// print nothing. The first Ctrl-C stops the render at the next chunk (nothing partial is
// written: the pass throws Cancelled before any Output runs); a second one ends the process.
#include <chrono>
#include <string>

#include "exec/work_observer.h"

namespace strata::app {

class PassProgress : public WorkObserver {
 public:
  // Installs the Ctrl-C handler for its lifetime; `indent` starts each line.
  explicit PassProgress(std::string indent = "    ");
  ~PassProgress() override;
  PassProgress(const PassProgress&) = delete;
  PassProgress& operator=(const PassProgress&) = delete;

  void progress(const std::string& node, int64_t done, int64_t total) override;
  bool cancelled() const override;
  // Ends a rewritten line before other output.
  void clear();

 private:
  std::string indent_;
  bool tty_;
  std::string node_;
  std::chrono::steady_clock::time_point start_;
  int lastTenth_ = -1;
  bool shown_ = false;
};

// "12 s", "4 min", "1.5 h": a time left or spent, as the progress lines say it.
std::string duration(double seconds);

// The exit status of a command stopped by Ctrl-C (128 + SIGINT, as shells report it).
constexpr int kInterruptedExit = 130;

}  // namespace strata::app
