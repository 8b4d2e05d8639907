// What a golden test run prints: the verdict table and the failure lines.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "measure/golden.h"

namespace strata::app {

namespace fs = std::filesystem;

std::string fmt(const char* f, double x) {
  char b[48];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

namespace {

std::string pct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f%%", 100 * x);
  return b;
}

std::string shortChannel(const std::string& c) {
  const auto dot = c.rfind('.');
  return dot == std::string::npos ? c : c.substr(dot + 1);
}

std::string detectText(const stats::MeanTest& t) {
  return std::isfinite(t.detectableRel) ? fmt("%.2f%%", 100 * t.detectableRel)
                                        : fmt("%.3g abs", t.detectableAbs);
}

}  // namespace

std::string verdictTable(const Verdict& v, const GoldenSettings& s) {
  std::ostringstream o;
  char line[320];
  std::snprintf(line, sizeof line, "  %-14s %-3s %8s %11s | %9s %7s %9s | %9s %7s %9s | %8s\n",
                "layer", "ch", "covered", "ref mean", "mean bias", "t", "detect", "trim bias", "t",
                "detect", "outliers");
  o << line;
  double bound = 0;
  for (const auto& l : v.layers) {
    const std::string outl = fmt("%.2f%%", 100 * l.pixels.outlierFraction);
    const char* mark = l.pass ? "" : "  FAIL";
    std::vector<std::string> chans;
    for (const auto& m : l.means)
      if (std::find(chans.begin(), chans.end(), m.channel) == chans.end())
        chans.push_back(m.channel);
    if (chans.empty()) {
      std::snprintf(line, sizeof line,
                    "  %-14s %-3s %8s %11s | %9s %7s %9s | %9s %7s %9s | %8s%s\n", l.layer.c_str(),
                    "-", "-", "-", "-", "-", "exact", "-", "-", "exact", outl.c_str(), mark);
      o << line;
      continue;
    }
    for (size_t i = 0; i < chans.size(); ++i) {
      const stats::MeanTest *mean = nullptr, *trim = nullptr;
      for (const auto& m : l.means)
        if (m.channel == chans[i]) (m.trimmed ? trim : mean) = &m;
      const stats::MeanTest& any = mean ? *mean : *trim;
      bound = std::max(bound, any.bound);
      auto cells = [&](const stats::MeanTest* t, std::string& bias, std::string& tt,
                       std::string& d) {
        // Built from a count, not assigned from literals: GCC 12 warns falsely (-Wrestrict)
        // on short literal assignments once this lambda is inlined.
        const std::string dash(1, '-');
        if (!t) {
          bias = tt = d = dash;
        } else if (t->missing) {
          bias = std::string("missing");
          tt = d = dash;
        } else {
          bias = pct(t->relBias());
          tt = fmt("%.2f", t->t) + (t->pass ? " " : "!");
          d = detectText(*t);
        }
      };
      std::string b1, t1, d1, b2, t2, d2;
      cells(mean, b1, t1, d1);
      cells(trim, b2, t2, d2);
      std::snprintf(
          line, sizeof line, "  %-14s %-3s %8lld %11.5g | %9s %7s %9s | %9s %7s %9s | %8s%s\n",
          i == 0 ? l.layer.c_str() : "", shortChannel(chans[i]).c_str(), (long long)any.covered,
          any.refMean, b1.c_str(), t1.c_str(), d1.c_str(), b2.c_str(), t2.c_str(), d2.c_str(),
          i == 0 ? outl.c_str() : "", i == 0 ? mark : "");
      o << line;
    }
  }
  o << "  reference of " << v.estimates << " estimates, " << v.testEstimates
    << " averaged here; a layer-mean test fails (!) beyond |t| " << fmt("%.2f", bound) << " ("
    << fmt("%g", s.falseAlarm) << " false alarms per graph, Bonferroni over its "
    << "mean and trimmed-mean tests); detect: the smallest relative bias found with "
    << "probability " << fmt("%g", s.power) << " (non-central t); trim: " << fmt("%g", 100 * s.trim)
    << "% cut at each end; outliers: values beyond |z| " << fmt("%g", s.z) << " (at most "
    << fmt("%g", 100 * s.maxOutliers) << "%)\n";
  return o.str();
}

std::vector<std::string> failureLines(const Verdict& v, const GoldenSettings& s) {
  std::vector<std::string> out = v.problems;
  for (const auto& l : v.layers) {
    if (l.pass) continue;
    std::string line = l.layer + ":";
    const stats::MeanTest* worst = nullptr;
    for (const auto& m : l.means)
      if (!m.pass && (!worst || std::fabs(m.t) > std::fabs(worst->t))) worst = &m;
    if (worst) {
      if (worst->missing)
        line += " channel " + shortChannel(worst->channel) + " missing";
      else
        line += std::string(worst->trimmed ? " trimmed mean " : " mean ") + pct(worst->relBias()) +
                " (" + shortChannel(worst->channel) + ", t " + fmt("%.2f", worst->t) + " beyond ±" +
                fmt("%.2f", worst->bound) + "; detectable " + detectText(*worst) + ")";
    }
    if (!l.pixels.pass)
      line += std::string(worst ? ";" : "") + " " + fmt("%.2f%%", 100 * l.pixels.outlierFraction) +
              " of values beyond |z| " + fmt("%g", s.z) + " (at most " +
              fmt("%g%%", 100 * s.maxOutliers) + ", max |z| " + fmt("%.1f", l.pixels.maxZ) + ")";
    out.push_back(line);
  }
  return out;
}

}  // namespace strata::app
