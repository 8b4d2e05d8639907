#pragma once
// `strata edit --script` on a graph of the test's own, in a temporary folder: what the editor
// tests drive (tests/editor_test.cpp, tests/editor_timeline_test.cpp). They need an X display:
// ctest runs them under xvfb-run.
#include <string>

#include "graph/graph.h"
#include "support/test_support.h"

namespace strata::test {

// The sphere scene, small and cheap: the viewport settles in a few frames on llvmpipe.
extern const char* const kSphereGraph;

std::string readFile(const std::string& path);
// The graph as saved, expecting it to load cleanly.
Graph loadSavedGraph(const std::string& path);

struct EditorSession {
  TempDir dir;
  std::string graph;
  explicit EditorSession(const std::string& text);

  // Runs `strata edit` on the graph with `script`; returns the exit status, fills `log`.
  int edit(const std::string& script, std::string* log = nullptr, const std::string& extra = "",
           const std::string& env = "");
};

}  // namespace strata::test
