#pragma once
// Shared test plumbing: one headless GL context per test binary, graphs from YAML text, and
// read-back of any node's output.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "exec/executor.h"
#include "exec/gpu_services.h"
#include "gl/context.h"
#include "graph/graph.h"

namespace strata::test {

GpuServices& gpu();  // creates the context on first use

// Parses YAML text (file label "test.yaml" in `dir`); fails the test on any diagnostic.
Graph graphFromText(const std::string& yaml, const std::string& dir = ".");

struct Pixels {
  int width = 0, height = 0;
  std::vector<float> rgba;
  const float* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};
Pixels readBack(const Resource& r);  // an ImageResource
Pixels readTexture(const gl::Texture& t);

// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> listing() const;  // file names inside, sorted

 private:
  std::filesystem::path path_;
};

void writeText(const std::string& path, const std::string& text);

// A 128×64 lat-long map, float EXR: `sky` everywhere but a square sun of (2r + 1)² texels centred
// on texel (40, 20) — 67° from +X towards +Y and 32° up in Blender's layout. Returns its path.
std::string writeSunMap(const TempDir& dir, const std::array<float, 3>& sun,
                        const std::array<float, 3>& sky, int radius = 1);

// Runs the strata binary; returns its exit status and captures stdout+stderr.
int runStrata(const std::string& args, std::string* output = nullptr);
// The same with an environment prefix ("env -u DISPLAY", "env STRATA_SHADER_DIR=x").
int runStrataWith(const std::string& env, const std::string& args, std::string* output = nullptr);
// Any shell command line, the same way (ffprobe reading a movie back).
int runCommand(const std::string& command, std::string* output = nullptr);

}  // namespace strata::test
