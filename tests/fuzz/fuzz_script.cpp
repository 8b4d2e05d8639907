// The editor's script parser, built without ImGui: any text either parses or throws Error with
// its file and line; a parsed step carries what its verb needs.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "base/error.h"
#include "editor/script_parse.h"

using namespace strata;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& s : editor::parseScript(text, "fuzz.txt")) {
      const size_t targets =
          s.verb == "drag" ? 2
          : s.verb == "move" || s.verb == "click" || s.verb == "double-click" || s.verb == "scroll"
              ? 1
              : s.targets.size();
      if (s.targets.size() != targets) std::abort();
      if (s.verb == "key" && s.keys.empty()) std::abort();
      if (s.button < 0 || s.button > 2) std::abort();
    }
  } catch (const Error& e) {
    if (std::string(e.what()).rfind("fuzz.txt:", 0) != 0) std::abort();  // names file and line
  }
  return 0;
}
