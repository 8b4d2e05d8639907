// strata edit: the node editor.
#include <regex>

#include "cli/commands.h"
#include "cli/session.h"
#include "editor/editor_app.h"

namespace strata::app {

void addEditCommand(CLI::App& cli, int& exitCode) {
  auto* cmd = cli.add_subcommand(
      "edit", "Open the node editor: rewire layers, tune parameters and layer gains, live");
  auto opts = std::make_shared<editor::EditOptions>();
  auto window = std::make_shared<std::string>("1600x1000");
  cmd->add_option("graph", opts->graph, "graph file to edit (created on first save if missing)");
  cmd->add_option("--script", opts->script,
                  "play mouse and keyboard input from FILE, then exit (tests, screenshots)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--window", *window, "window size WxH")->capture_default_str();
  cmd->add_option("--preview-divisor", opts->divisor,
                  "render the viewport at camera size / N (1, 2, 4, 8; default: at most 256 px)")
      ->check(CLI::IsMember({1, 2, 4, 8}));
  cmd->add_option("--recovery-seconds", opts->recoverySeconds,
                  "write unsaved edits for crash recovery this often")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  const RenamedOption maxPasses =
      addRenamedOption(cmd, "--max-passes", "--max-frames", opts->maxPasses,
                       "stop progressive refinement after N accumulation passes",
                       "the most progressive accumulation passes after an edit")
          .check(CLI::Range(1, 1 << 20));
  maxPasses.now->capture_default_str();
  cmd->callback([opts, window, maxPasses, &exitCode] {
    if (const std::string bad = checkRenamed({maxPasses}); !bad.empty()) {
      std::fprintf(stderr, "strata edit: %s\n", bad.c_str());
      exitCode = 2;
      return;
    }
    static const std::regex sizeRe(R"((\d+)x(\d+))");
    std::smatch m;
    if (!std::regex_match(*window, m, sizeRe) || std::stoi(m[1]) < 320 || std::stoi(m[2]) < 240 ||
        std::stoi(m[1]) > 8192 || std::stoi(m[2]) > 8192) {
      std::fprintf(stderr, "strata edit: --window expects WxH between 320x240 and 8192x8192\n");
      exitCode = 2;
      return;
    }
    opts->windowWidth = std::stoi(m[1]);
    opts->windowHeight = std::stoi(m[2]);
    opts->shaderDir = shaderDirectory();
    exitCode = editor::runEditor(*opts);
  });
}

}  // namespace strata::app
