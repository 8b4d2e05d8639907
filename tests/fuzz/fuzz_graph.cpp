// The graph loader with the compiler, and saving: any text either loads with diagnostics or
// loads cleanly; a clean graph compiles (or says why), saves in place to the very same text,
// and what any save writes loads back as the same graph.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "graph/compiler.h"
#include "graph/graph_text_save.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const Registry& reg = builtinRegistry();
  Diagnostics d;
  const Graph g = parseGraph(text, "fuzz.yaml", reg, d);
  for (const auto& item : d.items()) (void)item.format();
  if (!d.ok()) return 0;
  Diagnostics dc;
  (void)compileGraph(g, reg, dc);
  (void)dc.str();
  const TextSave s = saveGraphText(g, reg, text);
  if (s.preserved && s.text != text) std::abort();  // an unchanged graph saves byte for byte
  Diagnostics back;
  const Graph again = parseGraph(s.text, "fuzz.yaml", reg, back);
  if (!back.ok()) std::abort();  // what strata writes, strata reads
  if (saveGraph(again, reg) != saveGraph(g, reg)) std::abort();
  return 0;
}
