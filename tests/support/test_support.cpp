#include "support/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>

#include "graph/graph_yaml.h"
#include "io/image_io.h"
#include "nodes.h"

namespace strata::test {

GpuServices& gpu() {
  static std::unique_ptr<gl::HeadlessContext> ctx = gl::HeadlessContext::create(false);
  static GpuServices services(STRATA_SHADER_DIR, ctx->info());
  return services;
}

Graph graphFromText(const std::string& yaml, const std::string& dir) {
  Diagnostics diags;
  Graph g = parseGraph(yaml, (std::filesystem::path(dir) / "test.yaml").string(), builtinRegistry(),
                       diags);
  EXPECT_TRUE(diags.ok()) << diags.str();
  return g;
}

Pixels readTexture(const gl::Texture& t) {
  Pixels p;
  p.width = t.width();
  p.height = t.height();
  p.rgba = t.readRgba();
  return p;
}

Pixels readBack(const Resource& r) {
  const auto* img = dynamic_cast<const ImageResource*>(&r);
  if (!img) throw std::runtime_error("not an image");
  return readTexture(*img->texture);
}

TempDir::TempDir() {
  static std::atomic<int> n{0};
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("strata-test-" + std::to_string(rd()) + "-" + std::to_string(n++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<std::string> TempDir::listing() const {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(path_))
    out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

int runStrata(const std::string& args, std::string* output) {
  return runStrataWith("", args, output);
}

int runStrataWith(const std::string& env, const std::string& args, std::string* output) {
  return runCommand((env.empty() ? "" : env + " ") + std::string(STRATA_BINARY) + " " + args,
                    output);
}

int runCommand(const std::string& command, std::string* output) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::string text;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
  const int status = pclose(pipe);
  if (output) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string writeSunMap(const TempDir& dir, const std::array<float, 3>& sun,
                        const std::array<float, 3>& sky, int radius) {
  io::Image img;
  img.width = 128;
  img.height = 64;
  img.channels = {"R", "G", "B"};
  img.floatChannel = {true, true, true};
  img.pixels.resize(size_t(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const bool inSun = std::abs(x - 40) <= radius && std::abs(y - 20) <= radius;
      for (int c = 0; c < 3; ++c)
        img.pixels[(size_t(y) * img.width + x) * 3 + c] = inSun ? sun[c] : sky[c];
    }
  const std::string path = dir.file("sun.exr");
  io::writeImage(path, img);
  return path;
}

}  // namespace strata::test
