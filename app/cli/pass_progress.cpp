#include "cli/pass_progress.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace strata::app {

namespace {

std::atomic<int> gInterrupts{0};

extern "C" void onInterrupt(int) {
  // The second Ctrl-C is the user's insistence: the default action ends the process.
  if (gInterrupts.fetch_add(1) >= 1) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
  }
}

}  // namespace

std::string duration(double s) {
  char buf[32];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

PassProgress::PassProgress(std::string indent)
    : indent_(std::move(indent)), tty_(isatty(fileno(stderr))) {
  gInterrupts = 0;
  std::signal(SIGINT, onInterrupt);
}

PassProgress::~PassProgress() {
  clear();
  std::signal(SIGINT, SIG_DFL);
}

bool PassProgress::cancelled() const {
  return gInterrupts.load() > 0;
}

void PassProgress::clear() {
  if (tty_ && shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

void PassProgress::progress(const std::string& node, int64_t done, int64_t total) {
  const auto now = std::chrono::steady_clock::now();
  if (node != node_ || done == 1) {
    clear();
    node_ = node;
    start_ = now;
    lastTenth_ = -1;
  }
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || total <= 1) return;
  const double fraction = double(done) / double(total);
  const double left = elapsed / fraction * (1 - fraction);
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s  %3.0f%%  (%lld/%lld chunks)  %s left", indent_.c_str(),
                 node.c_str(), 100 * fraction, (long long)done, (long long)total,
                 duration(left).c_str());
    shown_ = true;
    if (done == total) clear();
  } else {
    const int tenth = int(10 * fraction);
    if (tenth == lastTenth_) return;
    lastTenth_ = tenth;
    std::fprintf(stderr, "%s%s %3.0f%% (%lld/%lld chunks), %s left\n", indent_.c_str(),
                 node.c_str(), 100 * fraction, (long long)done, (long long)total,
                 duration(left).c_str());
  }
  std::fflush(stderr);
}

}  // namespace strata::app
