// strata nodes : the node reference, generated from the same declarations validation reads.
#include <cstdio>

#include "cli/commands.h"
#include "graph/value.h"
#include "nodes.h"

namespace strata::app {

void addNodesCommand(CLI::App& cli, int&) {
  auto* cmd =
      cli.add_subcommand("nodes", "Print every node type with its ports and parameters (Markdown)");
  cmd->callback([] {
    for (const auto& d : builtinRegistry().all()) {
      std::printf("## %s\n\n%s\n\n", d.type.c_str(), d.doc.c_str());
      if (!d.inputs.empty()) {
        std::printf("| input | accepts | required | doc |\n| --- | --- | --- | --- |\n");
        for (const auto& i : d.inputs) {
          std::string acc;
          for (auto t : i.accepts) acc += (acc.empty() ? "" : ", ") + std::string(toString(t));
          std::printf("| `%s`%s | %s | %s | %s |\n", i.name.c_str(), i.multi ? " (list)" : "",
                      acc.c_str(), i.required ? "yes" : "no", i.doc.c_str());
          for (const auto& p : i.linkParams)
            std::printf("| `%s[].%s` | %s | | %s (default %s) |\n", i.name.c_str(), p.name.c_str(),
                        toString(p.type), p.doc.c_str(), formatValue(p.def).c_str());
        }
        std::printf("\n");
      }
      if (!d.outputs.empty()) {
        std::printf("| output | type | doc |\n| --- | --- | --- |\n");
        for (const auto& o : d.outputs) {
          // What an interactive camera move keeps of a stochastic output's estimate.
          std::string reuse;
          if (o.reuse == ViewReuse::Reproject)
            reuse = " (a camera move reprojects its estimate)";
          else if (o.reuse == ViewReuse::Bounded)
            reuse =
                " (a camera move keeps at most `" + d.historyParam + "` accumulation passes of it)";
          std::printf("| `%s` | %s | %s%s |\n", o.name.c_str(), toString(o.type), o.doc.c_str(),
                      reuse.c_str());
        }
        std::printf("\n");
      }
      if (!d.params.empty()) {
        std::printf(
            "| parameter | type | default | range | doc |\n| --- | --- | --- | --- | --- |\n");
        for (const auto& p : d.params) {
          std::string range;
          if (!p.choices.empty())
            for (const auto& c : p.choices) range += (range.empty() ? "" : ", ") + c;
          else if (std::isfinite(p.min) || std::isfinite(p.max))
            range = "[" + formatValue(p.min) + ", " + formatValue(p.max) + "]";
          std::printf("| `%s` | %s | %s | %s | %s |\n", p.name.c_str(), toString(p.type),
                      p.required ? "(required)" : formatValue(p.def).c_str(), range.c_str(),
                      p.doc.c_str());
        }
        std::printf("\n");
      }
    }
  });
}

}  // namespace strata::app
