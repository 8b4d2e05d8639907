// strata info: what this build and this GL are, and the limits a render runs under: the
// driver's loop limit (measured by a probe shader, gl/loop_probe.h) and the work budgets.
#include <cstdio>

#include "cli/commands.h"
#include "cli/session.h"
#include "farm/batch.h"

namespace strata::app {

void addInfoCommand(CLI::App& cli, int& exitCode) {
  auto* cmd = cli.add_subcommand(
      "info", "The build, the OpenGL renderer, and the limits renders run under");
  cmd->callback([&exitCode] {
    std::printf("build:            %s\n", buildId().c_str());
    auto session = GpuSession::open();
    if (!session) {
      exitCode = 2;
      return;
    }
    const gl::ContextInfo& i = session->gpu().info();
    std::printf("gl platform:      %s\n", i.platform.c_str());
    std::printf("gl renderer:      %s\n", i.renderer.c_str());
    std::printf("gl version:       %s\n", i.version.c_str());
    std::printf("max 2D texture:   %d\n", i.max2DTextureSize);
    std::printf("max 3D texture:   %d\n", i.max3DTextureSize);
    const WorkBudget asked;
    const WorkBudget used = effectiveBudget(asked, i.loopLimit);
    if (i.loopLimit > 0)
      std::printf(
          "loop limit:       %lld loop passes per invocation (the driver stops loops "
          "after that, silently; strata splits its work below it)\n",
          (long long)i.loopLimit);
    else
      std::printf("loop limit:       none found (a probe loop of 2^20 passes ran in full)\n");
    std::printf("loop budget:      %lld loop passes per invocation and dispatch (--loop-budget)\n",
                (long long)used.loopPasses);
    std::printf("dispatch budget:  %lld loop passes per dispatch (--dispatch-budget)\n",
                (long long)used.dispatchPasses);
  });
}

}  // namespace strata::app
