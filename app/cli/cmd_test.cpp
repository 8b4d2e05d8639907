// strata test [PATH...] : statistical golden tests as a user command. Each test is a settings
// file NAME.golden.yaml with its references in NAME/ beside it (app/golden.h). A run renders
// each graph with its settings' seed, judges every layer (per-pixel z-test and layer-mean
// t-test), prints a line per graph and `N passed, M failed`, writes JUnit XML, and for each
// failing layer a z-map and a difference image. --update writes the references; --perturb
// checks that each test's own perturbations turn their layers red.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "base/atomic_file.h"
#include "cli/commands.h"
#include "cli/session.h"
#include "graph/graph_animation.h"
#include "graph/graph_yaml.h"
#include "measure/golden.h"
#include "measure/test_reports.h"
#include "nodes.h"

namespace strata::app {

namespace fs = std::filesystem;

namespace {

using Case = JunitCase;

// The settings files PATHs name: a NAME.golden.yaml, a folder (each one in it), or a graph
// NAME.yaml (the NAME.golden.yaml beside it; with --update it may not exist yet).
std::vector<std::string> collect(const std::vector<std::string>& paths, bool update,
                                 std::vector<std::string>& errors,
                                 std::vector<std::string>& create) {
  std::vector<std::string> out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.path().filename().string().ends_with(".golden.yaml"))
          found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) errors.push_back(p + ": no golden tests (NAME.golden.yaml) in it");
      out.insert(out.end(), found.begin(), found.end());
    } else if (p.ends_with(".golden.yaml")) {
      if (!fs::exists(p, ec))
        errors.push_back(p + ": not found");
      else
        out.push_back(p);
    } else if (p.ends_with(".yaml") && fs::exists(p, ec)) {
      const std::string s = settingsPathForGraph(p);
      if (fs::exists(s, ec)) {
        out.push_back(s);
      } else if (update) {
        create.push_back(s);
        out.push_back(s);
      } else {
        errors.push_back(p + ": no golden test beside it (" + s + "); `strata test --update " + p +
                         "` makes one");
      }
    } else {
      errors.push_back(p + ": not found (a NAME.golden.yaml, a folder of them, or a graph)");
    }
  }
  return out;
}

std::string seedsText(uint32_t first, int n) {
  return n == 1 ? "seed " + std::to_string(first)
                : "seeds " + std::to_string(first) + ".." + std::to_string(first + n - 1);
}

// The mean test or per-pixel test that made a layer red, in a few words.
std::string layerSummary(const Verdict& v, const std::string& layer) {
  for (const auto& l : v.layers) {
    if (l.layer != layer) continue;
    const stats::MeanTest* worst = nullptr;
    for (const auto& m : l.means)
      if (!worst || std::fabs(m.t) / m.bound > std::fabs(worst->t) / worst->bound) worst = &m;
    char b[160];
    if (worst)
      std::snprintf(b, sizeof b, "%s %s t %+.1f/%.1f, %.1f%% out", l.pass ? "pass" : "RED",
                    worst->trimmed ? "trimmed" : "mean", worst->t, worst->bound,
                    100 * l.pixels.outlierFraction);
    else
      std::snprintf(b, sizeof b, "%s %.1f%% out", l.pass ? "pass" : "RED",
                    100 * l.pixels.outlierFraction);
    return b;
  }
  return "no such layer";
}

std::string fmtPct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, std::isfinite(x) ? "%.2f%%" : "-", 100 * x);
  return b;
}

bool layerFails(const Verdict& v, const std::string& layer, bool& found) {
  found = false;
  for (const auto& l : v.layers)
    if (l.layer == layer) {
      found = true;
      return !l.pass;
    }
  return false;
}

}  // namespace

void addTestCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::vector<std::string> paths;
    std::string outDir = "out/test", junit;
    bool update = false, perturb = false, quick = false, verbose = false;
    int runs = 1, perturbRuns = 0;
    std::string markdown;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand(
      "test",
      "Statistical golden tests: render each test's graph and judge every layer against its "
      "reference (NAME.golden.yaml beside the folder NAME/ of references)");
  cmd->add_option("paths", o->paths,
                  "NAME.golden.yaml files, folders of them, or graphs with one beside them "
                  "(default: the current folder)");
  cmd->add_option("-o,--output", o->outDir,
                  "folder for the renders, and per failing layer NAME.LAYER.z.png and "
                  "NAME.LAYER.diff.png (default out/test)");
  cmd->add_option("--junit", o->junit, "write JUnit XML for CI systems");
  cmd->add_flag("--update", o->update,
                "write the references (and a settings file for a graph that has none), and "
                "print how far each layer moved from the old references");
  cmd->add_option("--runs", o->runs,
                  "judge N independent runs, each averaging the test's test_estimates "
                  "estimates from the next seeds (the false-alarm check)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--perturb-runs", o->perturbRuns,
                  "with --perturb: runs per perturbation (default: --runs)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--markdown", o->markdown,
                  "write a Markdown table: per test and perturbation, how often it turned its "
                  "layers red, and the smallest bias each layer detects");
  cmd->add_flag("--perturb", o->perturb,
                "also render each test's perturbations: each must turn its layers red");
  cmd->add_flag("--quick", o->quick, "with --perturb: only the perturbations marked quick");
  cmd->add_flag("-v,--verbose", o->verbose, "print every layer's statistics");
  cmd->callback([o, &exitCode] {
    std::vector<std::string> errors, create;
    const auto files = collect(o->paths.empty() ? std::vector<std::string>{"."} : o->paths,
                               o->update, errors, create);
    std::vector<Case> cases;
    std::vector<PowerRow> table;
    int passed = 0, failed = 0;
    for (const auto& e : errors) {
      std::printf("FAIL  %s\n", e.c_str());
      cases.push_back({e, e, "", 0});
      ++failed;
    }
    std::unique_ptr<GpuSession> session;
    for (const auto& file : files) {
      const auto t0 = std::chrono::steady_clock::now();
      auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      };
      GoldenSettings s;
      try {
        if (std::find(create.begin(), create.end(), file) != create.end()) {
          writeTextAtomically(file, defaultGoldenSettings(""));
          std::printf("wrote %s (default settings: review them)\n", file.c_str());
        }
        s = loadGoldenSettings(file);
        for (const auto& n : s.notes) std::fprintf(stderr, "%s\n", n.c_str());
      } catch (const std::exception& e) {
        std::printf("FAIL  %s\n", e.what());
        cases.push_back({file, e.what(), "", 0});
        ++failed;
        continue;
      }
      auto g = loadForRun(s.graph, {{}, s.size});
      if (!g) {
        std::printf("FAIL  %s: the graph %s does not load (above)\n", s.name.c_str(),
                    s.graph.c_str());
        cases.push_back({s.name, "graph " + s.graph + " does not load", "", 0});
        ++failed;
        continue;
      }
      if (s.shotFrame) {
        std::string why;
        if (!g->animation)
          why = "shot_frame " + std::to_string(*s.shotFrame) + ": the graph " + s.graph +
                " has no animation";
        else if (*s.shotFrame < g->animation->first || *s.shotFrame > g->animation->last)
          why = "shot_frame " + std::to_string(*s.shotFrame) +
                " is outside the animation's frames " + std::to_string(g->animation->first) + "-" +
                std::to_string(g->animation->last);
        else
          why = applyAnimationFrame(*g, builtinRegistry(), *s.shotFrame);
        if (!why.empty()) {
          std::printf("FAIL  %s: %s\n", s.name.c_str(), why.c_str());
          cases.push_back({s.name, why, "", 0});
          ++failed;
          continue;
        }
      }
      if (!session && !(session = GpuSession::open())) {
        exitCode = 2;
        return;
      }
      const std::string out = (fs::path(o->outDir) / s.name).string();
      try {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (o->update) {
          // Old layer means first: what moved is the review's first question.
          std::map<std::string, stats::ReferenceStats> before;
          for (const auto& e : fs::directory_iterator(s.referenceDir, ec))
            if (e.path().filename().string().ends_with(".stats.yaml")) {
              try {
                before[e.path().filename().string()] = stats::readReferenceStats(e.path().string());
              } catch (const std::exception&) {
              }
            }
          const std::string scratch = (fs::path(out) / ".estimates").string();
          fs::create_directories(scratch, ec);
          EstimateRenderer r(session->gpu(), scratch);
          const auto refs = buildReference(
              r, *g, s.referenceSeed, s.estimates, s.passes, s.trim, scratch, [&](int i) {
                std::printf("\r%s: estimate %d/%d", s.name.c_str(), i, s.estimates);
                std::fflush(stdout);
              });
          fs::remove_all(scratch, ec);
          fs::create_directories(s.referenceDir, ec);
          // References of files the graph no longer writes would fail every later run.
          for (const auto& e : fs::directory_iterator(s.referenceDir, ec)) {
            const std::string n = e.path().filename().string();
            for (const char* ext : {".var.exr", ".stats.yaml", ".exr"})
              if (n.ends_with(ext)) {
                const std::string exr = n.substr(0, n.size() - std::strlen(ext)) + ".exr";
                if (!refs.count(exr)) fs::remove(e.path(), ec);
                break;
              }
          }
          std::printf("\rUPDATED  %s: %d estimates x %d passes at %s, %.1f s\n", s.name.c_str(),
                      s.estimates, s.passes, s.size.c_str(), seconds());
          for (const auto& [name, res] : refs) {
            writeReference(s.referenceDir, name, res);
            const std::string stats = fs::path(name).stem().string() + ".stats.yaml";
            std::printf("    wrote %s (+ .var.exr, .stats.yaml)\n",
                        (fs::path(s.referenceDir) / name).c_str());
            if (!before.count(stats)) {
              std::printf("    new reference (nothing to compare with)\n");
              continue;
            }
            std::map<std::string, stats::ReferenceShift> worst;  // per layer, largest |sigmas|
            for (const auto& sh : stats::referenceShift(before[stats], res.stats))
              if (!worst.count(sh.layer) ||
                  std::fabs(sh.sigmas) > std::fabs(worst[sh.layer].sigmas))
                worst[sh.layer] = sh;
            std::printf(
                "    moved from the old reference (per layer, the channel that moved most):\n");
            for (const auto& l : res.stats.layers) {
              if (!worst.count(l.layer)) {
                std::printf("      %-14s new layer\n", l.layer.c_str());
                continue;
              }
              const auto& sh = worst[l.layer];
              std::printf("      %-14s %s %+8.3f%% (%+.1f sigma), covered %lld -> %lld\n",
                          l.layer.c_str(), sh.channel.c_str(), 100 * sh.relative, sh.sigmas,
                          (long long)sh.oldCovered, (long long)sh.newCovered);
            }
          }
          cases.push_back({s.name, "", "", seconds()});
          ++passed;
          continue;
        }
        EstimateRenderer r(session->gpu(), out);
        // The unchanged graph, then (with --perturb) each perturbation.
        struct Variant {
          std::string name;
          Graph graph;
          const Perturbation* p = nullptr;
          int red = 0, runs = 0;
          std::string detail;
        };
        std::map<std::string, double> detectable;  // per layer, from the first unchanged run
        int v0estimates = 0;
        std::vector<Variant> variants;
        variants.push_back({"", *g, nullptr, 0, 0, ""});
        if (o->perturb)
          for (const auto& p : s.perturbations) {
            if (o->quick && !p.quick) continue;
            Graph v = *g;
            for (const auto& set : p.sets)
              if (const std::string e = applyOverride(v, builtinRegistry(), set); !e.empty())
                throw Error(s.file + ": perturbation '" + p.name + "': " + e);
            variants.push_back({p.name, v, &p, 0, 0, ""});
          }
        if (o->perturb && variants.size() == 1)
          std::printf("      %s: no perturbations%s in %s\n", s.name.c_str(),
                      o->quick ? " marked quick" : "", s.file.c_str());
        const int perturbRuns = o->perturbRuns > 0 ? o->perturbRuns : o->runs;
        for (int k = 0; k < o->runs; ++k) {
          // Run k averages the estimates of seeds seed + k·R .. seed + k·R + R − 1. Seed by
          // seed, every variant renders in turn, so what a perturbation does not reach stays
          // cached in the executor (a kd change re-runs IsoBeauty, not Scatter).
          const uint32_t seed = s.seed + uint32_t(k * s.testEstimates);
          const uint64_t last = uint64_t(seed) + uint64_t(s.testEstimates) - 1;
          if (last >= s.referenceSeed && seed < s.referenceSeed + uint32_t(s.estimates))
            throw Error(s.file + ": seeds " + std::to_string(seed) + " to " + std::to_string(last) +
                        " meet the reference's; use fewer --runs");
          const auto c0 = std::chrono::steady_clock::now();
          const size_t active = k < perturbRuns ? variants.size() : 1;
          std::vector<Estimates> rendered(active);
          for (int i = 0; i < s.testEstimates; ++i)
            for (size_t vi = 0; vi < active; ++vi)
              rendered[vi].push_back(r.render(variants[vi].graph, seed + uint32_t(i), s.passes));
          const double secs =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count() /
              double(active);
          for (size_t vi = 0; vi < active; ++vi) {
            Variant& var = variants[vi];
            const Verdict v = judge(rendered[vi], s.referenceDir, s);
            std::string caseName = s.name;
            if (var.p) caseName += " [" + var.name + "]";
            if (o->runs > 1) caseName += " " + seedsText(seed, s.testEstimates);
            Case c{caseName, "", verdictTable(v, s), secs};
            ++var.runs;
            v0estimates = v.estimates;
            if (!var.p && k == 0)
              for (const auto& l : v.layers)
                for (const auto& m : l.means)
                  if (!detectable.count(l.layer) || m.detectableRel < detectable[l.layer])
                    detectable[l.layer] = m.detectableRel;
            if (!var.p) {
              var.red += !v.pass;
              // The graph as it is must pass.
              std::printf("%s  %-22s %s, %zu layers, %.1f s\n", v.pass ? "PASS" : "FAIL",
                          s.name.c_str(), seedsText(seed, s.testEstimates).c_str(), v.layers.size(),
                          secs);
              if (!v.pass) {
                std::string why;
                for (const auto& line : failureLines(v, s)) {
                  std::printf("      %s\n", line.c_str());
                  why += line + "\n";
                }
                std::vector<std::string> images;
                try {
                  images = writeFailureImages(rendered[vi], v, s.referenceDir, out, s.z);
                } catch (const std::exception& e) {
                  why += std::string("(no failure images: ") + e.what() + ")\n";
                }
                for (const auto& im : images) why += "image: " + im + "\n";
                if (!images.empty())
                  std::printf("      z-maps and differences: %s/*.z.png, *.diff.png\n",
                              out.c_str());
                c.failure = why;
              }
              if (o->verbose) std::printf("%s", c.output.c_str());
            } else {
              // A perturbation must turn every layer it names red.
              bool all = true;
              std::string missing;
              for (const auto& layer : var.p->fails) {
                bool found = false;
                const bool f = layerFails(v, layer, found);
                if (!found)
                  missing += " " + layer + " (no such layer)";
                else if (!f)
                  missing += " " + layer + " (" + layerSummary(v, layer) + ")";
                all = all && f;
              }
              var.red += all;
              for (const auto& layer : var.p->fails)
                var.detail += "      " + seedsText(seed, s.testEstimates) + " " + layer + ": " +
                              layerSummary(v, layer) + "\n";
              if (!all) c.failure = "perturbation '" + var.name + "' did not turn red:" + missing;
              if (o->verbose) std::printf("%s\n%s", caseName.c_str(), c.output.c_str());
            }
            (c.failure.empty() ? passed : failed) += 1;
            cases.push_back(c);
          }
          std::fflush(stdout);
        }
        for (const auto& var : variants) {
          // The table names the layers a perturbation must turn red, with the bias each
          // detects; for the unchanged graph, every noisy layer's.
          std::string layers, detect;
          std::vector<std::string> shown;
          if (var.p) {
            shown = var.p->fails;
          } else {
            for (const auto& [l, d] : detectable) shown.push_back(l);
          }
          for (const auto& l : shown) {
            if (var.p) layers += (layers.empty() ? "" : ", ") + l;
            const auto d = detectable.find(l);
            detect += (detect.empty() ? "" : ", ") + l + " " +
                      (d == detectable.end() ? std::string("-") : fmtPct(d->second));
          }
          table.push_back({s.name, var.p ? var.name : "unchanged", layers, var.red, var.runs,
                           detect, s.testEstimates, v0estimates, s.falseAlarm});
          if (!var.p) continue;
          layers.clear();
          for (const auto& l : var.p->fails) layers += (layers.empty() ? "" : "+") + l;
          std::printf("%s  %-22s [%s] turns %s red in %d of %d runs\n",
                      var.red == perturbRuns ? "PASS" : "FAIL", s.name.c_str(), var.name.c_str(),
                      layers.c_str(), var.red, perturbRuns);
          std::printf("%s", var.detail.c_str());
        }
      } catch (const std::exception& e) {
        std::printf("FAIL  %s: %s\n", s.name.c_str(), e.what());
        cases.push_back({s.name, e.what(), "", seconds()});
        ++failed;
      }
    }
    if (!o->markdown.empty()) {
      try {
        writeTextAtomically(o->markdown, powerTable(table));
        std::printf("power table written to %s\n", o->markdown.c_str());
      } catch (const std::exception& e) {
        std::cerr << "strata test: " << e.what() << "\n";
        exitCode = 1;
      }
    }
    std::printf("%d passed, %d failed\n", passed, failed);
    if (!o->junit.empty()) {
      try {
        writeTextAtomically(o->junit, junitXml(cases));
      } catch (const std::exception& e) {
        std::cerr << "strata test: " << e.what() << "\n";
        exitCode = 1;
      }
    }
    if (failed) exitCode = 1;
  });
}

}  // namespace strata::app
