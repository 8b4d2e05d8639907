#include "editor/recovery.h"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/atomic_file.h"

namespace fs = std::filesystem;

namespace strata::editor {

std::string recoveryPathFor(const std::string& graphFile) {
  if (!graphFile.empty()) {
    const fs::path p(graphFile);
    std::string hidden(1, '.');  // appended piecewise: GCC 12 warns wrongly on "." + string
    hidden += p.filename().string();
    hidden += ".recovery";
    return (p.parent_path() / hidden).string();
  }
  const char* home = std::getenv("HOME");
  const fs::path cache = std::getenv("XDG_CACHE_HOME") ? fs::path(std::getenv("XDG_CACHE_HOME"))
                                                       : fs::path(home ? home : "/tmp") / ".cache";
  return (cache / "strata" / "untitled.recovery").string();
}

std::optional<Recovered> findRecovery(const std::string& graphFile) {
  const std::string path = recoveryPathFor(graphFile);
  std::error_code ec;
  const auto recTime = fs::last_write_time(path, ec);
  if (ec) return std::nullopt;
  if (!graphFile.empty()) {
    const auto graphTime = fs::last_write_time(graphFile, ec);
    if (!ec && graphTime > recTime) return std::nullopt;  // saved after the recovery was written
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return std::nullopt;
  Recovered r{path, text.str(), ""};
  const auto sys = std::chrono::file_clock::to_sys(recTime);
  const std::time_t t = std::chrono::system_clock::to_time_t(sys);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  r.written = stamp;
  return r;
}

std::string writeRecovery(const std::string& path, const std::string& graphFile,
                          const std::string& yaml) {
  try {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    const std::string text = "# strata: unsaved edits of " +
                             (graphFile.empty() ? std::string("a new graph") : graphFile) + "\n" +
                             yaml;
    writeTextAtomically(path, text);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

void removeRecovery(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace strata::editor
