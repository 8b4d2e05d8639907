// The jobs-file parser and the expansion into items (what `strata batch` plans before anything
// renders): any text either parses or gives file:line:col errors, and what parses expands into
// named items or says why, without a crash, a hang or a giant allocation.
#include <cstdint>
#include <string>

#include "batch/items.h"
#include "batch/jobs_file.h"

using namespace strata;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Diagnostics d;
  const batch::JobsFile jobs = batch::parseJobs(text, "jobs.yaml", d);
  if (!d.ok()) return 0;
  const auto items = batch::expandJobs(jobs, d);
  for (const auto& it : items) (void)it.name.size();
  return 0;
}
