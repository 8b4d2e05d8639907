#pragma once
// Every file strata writes appears whole or not at all: it is written to a temporary name in
// the target's folder (same file system, so the rename is atomic) and renamed at the end.
#include <functional>
#include <string>

namespace strata {

// `write` receives the temporary path (same extension as `path`, so format libraries that
// choose by extension still work). Throws Error; the temporary file never survives a failure.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string&)>& write);

// A whole text file, atomically (graphs, recovery files, reports). Throws Error.
void writeTextAtomically(const std::string& path, const std::string& text);

// A clear error when `dir` cannot take new files (missing, not a folder, read-only).
void requireWritableDirectory(const std::string& dir);

}  // namespace strata
