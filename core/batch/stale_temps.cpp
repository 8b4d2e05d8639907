#include "batch/stale_temps.h"

#include <algorithm>
#include <cctype>

namespace fs = std::filesystem;

namespace strata::batch {

namespace {

bool digits(const std::string& s, size_t from, size_t to) {
  return to > from && std::all_of(s.begin() + long(from), s.begin() + long(to),
                                  [](char c) { return std::isdigit((unsigned char)c); });
}

fs::path folderOf(const std::string& target) {
  const fs::path t(target);
  return t.has_parent_path() ? t.parent_path() : fs::path(".");
}

}  // namespace

bool isTemporaryOf(const std::string& name, const std::string& target) {
  const fs::path t(target);
  std::string head(1, '.');  // appended piecewise: GCC 12's -Wrestrict misfires on "." + string
  head += t.stem().string();
  head += ".tmp-";
  const std::string ext = t.extension().string();
  if (name.size() <= head.size() + ext.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
    return false;
  // PID-N between them, both decimal.
  const size_t end = name.size() - ext.size();
  const size_t dash = name.find('-', head.size());
  return dash != std::string::npos && dash < end && digits(name, head.size(), dash) &&
         digits(name, dash + 1, end);
}

std::vector<std::string> removeStaleTemporaries(const std::vector<std::string>& targets,
                                                fs::file_time_type runStart) {
  std::vector<std::string> removed;
  std::vector<fs::path> folders;
  for (const auto& t : targets) {
    const fs::path dir = folderOf(t);
    if (std::find(folders.begin(), folders.end(), dir) == folders.end()) folders.push_back(dir);
  }
  for (const auto& dir : folders) {
    std::error_code ec;
    for (const auto& f : fs::directory_iterator(dir, ec)) {
      const std::string name = f.path().filename().string();
      if (name.empty() || name[0] != '.') continue;
      const bool ours = std::any_of(targets.begin(), targets.end(), [&](const std::string& t) {
        return folderOf(t) == dir && isTemporaryOf(name, t);
      });
      if (!ours) continue;
      std::error_code e2;
      const auto written = fs::last_write_time(f.path(), e2);
      if (e2 || written >= runStart) continue;
      if (fs::remove(f.path(), e2)) removed.push_back(f.path().string());
    }
  }
  return removed;
}

}  // namespace strata::batch
