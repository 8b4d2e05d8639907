#pragma once
// Cleaning up after a killed run. Outputs are written atomically (core/base/atomic_file.h: a
// temporary `.STEM.tmp-PID-N.EXT` beside the target, renamed when whole), so a kill leaves no
// partial output but may leave such a temporary. Before an item renders, its own targets'
// temporaries are removed — only that exact pattern, only for files this item writes, and only
// when older than this run's start as stamped by the same file system (so clocks of other hosts
// do not matter, and a live writer, whose file is younger, keeps its file). A PID cannot tell:
// on a shared file system it may belong to another host.
#include <filesystem>
#include <string>
#include <vector>

namespace strata::batch {

// Is `name` the temporary writeFileAtomically makes for `target`'s file name?
bool isTemporaryOf(const std::string& name, const std::string& target);

// Removes the temporaries of `targets` last written before `runStart`; returns what it removed.
std::vector<std::string> removeStaleTemporaries(const std::vector<std::string>& targets,
                                                std::filesystem::file_time_type runStart);

}  // namespace strata::batch
