#include "measure/work_scaling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "graph/param_view.h"
#include "nodes.h"

namespace strata::app {

namespace {

// The pass's GPU ms with its first sample parameter at `count`, median of `runs` fresh runs.
double timeAt(const Graph& base, GpuSession& session, const std::string& node,
              const std::string& param, int count, int runs) {
  Graph g = base;  // its Outputs wait: writeOutputs is off
  g.find(node)->setParam(param, int64_t(count));
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    Executor fresh(session.gpu(), builtinRegistry());
    fresh.setGraph(g);
    RunSettings rs = runSettingsFor(g, 1000 + i, "");
    rs.writeOutputs = false;
    for (const auto& n : fresh.run(rs).nodes)
      if (n.id == node) ms.push_back(n.gpuMs);
  }
  return median(ms);
}

}  // namespace

int runScaling(const Graph& g, GpuSession& session, const ScalingOptions& o) {
  const Registry& reg = builtinRegistry();
  std::printf(
      "%s on %s: GPU ms of each stochastic pass as its sample count doubles (median of %d "
      "fresh runs; loop limit %lld)\n",
      g.file.c_str(), session.info().renderer.c_str(), o.runs,
      (long long)session.gpu().loopLimit());
  int found = 0;
  for (const auto& n : g.nodes) {
    const NodeDecl* d = reg.find(n.type);
    if (!d || !d->stochastic || d->sampleParams.empty()) continue;
    if (!o.only.empty() && n.id != o.only) continue;
    ++found;
    const std::string param = d->sampleParams.front();
    std::printf(
        "\n%s (%s): %s\n\n| %s | GPU ms | ms per sample | time ratio to half the count |\n"
        "| ---: | ---: | ---: | ---: |\n",
        n.id.c_str(), n.type.c_str(), param.c_str(), param.c_str());
    std::vector<double> counts, times;
    try {
      timeAt(g, session, n.id, param, 16, 1);  // warm-up: loading, shader compiles
      for (int c = 16; c <= o.maxCount; c *= 2) {
        const double ms = timeAt(g, session, n.id, param, c, o.runs);
        const std::string ratio =
            times.empty() ? "" : std::to_string(ms / times.back()).substr(0, 4);
        std::printf("| %d | %.1f | %.4f | %s |\n", c, ms, ms / c, ratio.c_str());
        std::fflush(stdout);
        counts.push_back(c);
        times.push_back(ms);
      }
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return 1;
    }
    // The slope of log time over log count on the upper half of the sweep: 1 on full work.
    const size_t from = counts.size() / 2;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double m = double(counts.size() - from);
    for (size_t i = from; i < counts.size(); ++i) {
      const double x = std::log(counts[i]), y = std::log(std::max(times[i], 1e-9));
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    if (m >= 2)
      std::printf(
          "\nslope of log time over log %s, %g to %g: %.2f (1 on full work; a pass cut "
          "short flattens towards 0)\n",
          param.c_str(), counts[from], counts.back(), (m * sxy - sx * sy) / (m * sxx - sx * sx));
  }
  if (!found) {
    std::cerr << "strata bench --scaling: " << (o.only.empty() ? "the graph has no" : "no")
              << " stochastic pass" << (o.only.empty() ? "" : " '" + o.only + "'") << "\n";
    return 1;
  }
  return 0;
}

}  // namespace strata::app
