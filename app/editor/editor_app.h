#pragma once
// `strata edit`: the window, the panels and the loop that ties them to the live renderer.
#include <string>

namespace strata::editor {

struct EditOptions {
  std::string graph;   // may not exist yet: Ctrl+S creates it
  std::string script;  // script mode (see script.h)
  int windowWidth = 1600, windowHeight = 1000;
  int divisor = 0;              // preview resolution; 0 = largest side at most 256 px
  double recoverySeconds = 20;  // how often unsaved edits are written for crash recovery
  int maxPasses = 256;          // progressive refinement stops here
  std::string shaderDir;
};

// Returns the process exit status: 0, 1 for a failed script, 2 when no window can be had.
int runEditor(const EditOptions& options);

}  // namespace strata::editor
