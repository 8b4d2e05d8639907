#include "base/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "base/error.h"

namespace fs = std::filesystem;

namespace strata {

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string&)>& write) {
  static std::atomic<int> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  requireWritableDirectory(dir.string());
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict, bug 105329) on "." + std::string.
  std::string tmpName(1, '.');
  tmpName += target.stem().string();
  tmpName += ".tmp-";
  tmpName += std::to_string(getpid());
  tmpName += '-';
  tmpName += std::to_string(counter++);
  tmpName += target.extension().string();
  const fs::path tmp = dir / tmpName;
  try {
    write(tmp.string());
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void writeTextAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(path + ": cannot write");
  });
}

void requireWritableDirectory(const std::string& dir) {
  std::error_code ec;
  const fs::path p = dir.empty() ? fs::path(".") : fs::path(dir);
  if (!fs::exists(p, ec)) throw Error(p.string() + ": output folder does not exist");
  if (!fs::is_directory(p, ec)) throw Error(p.string() + ": output path is not a folder");
  if (access(p.c_str(), W_OK) != 0) throw Error(p.string() + ": output folder is not writable");
}

}  // namespace strata
