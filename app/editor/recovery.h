#pragma once
// Crash recovery: while a graph has unsaved changes the editor writes them, every few seconds,
// to a hidden file beside the graph. A clean exit or a save removes it; finding one on start
// means the last session died with edits, and the editor offers them back.
#include <optional>
#include <string>

namespace strata::editor {

// `.NAME.recovery` beside the graph, or ~/.cache/strata/untitled.recovery for a new graph.
std::string recoveryPathFor(const std::string& graphFile);

struct Recovered {
  std::string path;     // the recovery file
  std::string text;     // the graph as YAML
  std::string written;  // when, for the user
};

// The recovery file for `graphFile`, when there is one newer than the graph itself.
std::optional<Recovered> findRecovery(const std::string& graphFile);

// Atomic, like every file strata writes. Returns "" or why it failed.
std::string writeRecovery(const std::string& path, const std::string& graphFile,
                          const std::string& yaml);
void removeRecovery(const std::string& path);

}  // namespace strata::editor
