#pragma once
// Who watches a long render between its chunks (exec/chunked_work.h): the command line's
// progress line and Ctrl-C, the editor's progress on a node and its Stop.
#include <cstdint>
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

// A render stopped by its observer: nothing of it is written.
class Cancelled : public Error {
 public:
  explicit Cancelled(const std::string& what) : Error(what) {}
};

}  // namespace strata
