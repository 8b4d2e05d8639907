#pragma once
// Who watches a long render between its chunks (exec/chunked_work.h): the command line's
// progress line and Ctrl-C, the editor's progress on a node and its Stop.
#include <cstdint>
#include <exception>
#include <string>

#include "base/error.h"

namespace strata {

class WorkObserver {
 public:
  virtual ~WorkObserver() = default;
  // After a chunk of `node`'s frame finished on the GPU: `done` of `total` chunks.
  virtual void progress(const std::string& node, int64_t done, int64_t total) {
    (void)node, (void)done, (void)total;
  }
  // Asked between chunks: true stops the render at the next chunk (it throws Cancelled).
  virtual bool cancelled() const { return false; }
};

// A pass that used up its run's time slice (RunSettings::sliceMs, the editor's) between two
// chunks: the executor keeps what the pass had published before, and the next run with the
// same frame to do resumes at the chunk it stopped at. Not an error.
class Suspended : public std::exception {
 public:
  Suspended(int64_t done, int64_t total) : done(done), total(total) {}
  const char* what() const noexcept override { return "suspended between chunks"; }
  int64_t done, total;  // chunks of the frame's plan
};

// A render stopped by its observer: nothing of it is written.
class Cancelled : public Error {
 public:
  explicit Cancelled(const std::string& what) : Error(what) {}
};

}  // namespace strata
