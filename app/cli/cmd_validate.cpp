// strata validate GRAPH... : every check short of rendering, input files included.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/session.h"
#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "nodes.h"

namespace strata::app {

void addValidateCommand(CLI::App& cli, int& exitCode) {
  auto graphs = std::make_shared<std::vector<std::string>>();
  auto* cmd = cli.add_subcommand("validate", "Check graphs without rendering");
  cmd->add_option("graphs", *graphs, "graph files")->required();
  cmd->callback([graphs, &exitCode] {
    const Registry& reg = builtinRegistry();
    for (const auto& path : *graphs) {
      Diagnostics diags;
      Graph g = loadGraphFile(path, reg, diags);
      CompiledGraph c;
      if (diags.ok()) c = compileGraph(g, reg, diags);
      // Resource nodes read their files at render time; say now if one is missing.
      if (diags.ok())
        for (const auto& n : g.nodes) {
          const NodeDecl* d = reg.find(n.type);
          if (d->category != NodeCategory::Resource) continue;
          bool missing = false;
          for (const auto& p : n.params) {
            const ParamDecl* pd = d->param(p.name);
            if (!pd || pd->type != ParamType::Path) continue;
            std::filesystem::path f(std::get<std::string>(p.value));
            if (f.is_relative()) f = std::filesystem::path(g.directory()) / f;
            if (!std::filesystem::exists(f)) {
              diags.error(p.loc, n.id, "'" + p.name + "': file not found: " + f.string());
              missing = true;
            }
          }
          // The readers' own checks: headers, data sizes, complete streams (what render says).
          if (!missing && d->checkFiles)
            d->checkFiles(n, ParamView(d->params, n.params), g.directory(), diags);
        }
      if (!diags.ok()) {
        std::cerr << diags.str();
        exitCode = 1;
        continue;
      }
      std::printf("%s: ok (%zu nodes run", path.c_str(), c.order.size());
      if (!c.pruned.empty()) {
        std::printf("; pruned:");
        for (const auto& p : c.pruned) std::printf(" %s", p.c_str());
      }
      std::printf(")\n");
    }
  });
}

}  // namespace strata::app
