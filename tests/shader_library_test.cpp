// Shader loading: includes, defines, errors that name the file, line and node; GLSL mirrors.
#include <gtest/gtest.h>

#include <filesystem>

#include "gl/shader_library.h"
#include "sampling/paper_sampling.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct ShaderDir {
  test::TempDir dir;
  ShaderDir() { std::filesystem::copy(STRATA_SHADER_DIR "/common", dir.path() / "common"); }
};

}  // namespace

TEST(ShaderLibrary, ExpandsIncludesOnceAndPlacesDefines) {
  test::gpu();
  ShaderDir d;
  test::writeText(d.dir.file("a.glsl"), "float a() { return 1.0; }\n");
  test::writeText(d.dir.file("t.comp"),
                  "#include \"a.glsl\"\n#include \"a.glsl\"\nvoid main() {}\n");
  unsetenv("STRATA_SHADER_DIR");
  gl::ShaderLibrary lib(d.dir.path().string());
  std::vector<std::string> files;
  const std::string src = lib.expand("t.comp", {{"FOO", "3"}}, files);
  EXPECT_EQ(src.rfind("#version 450 core\n#define FOO 3\n", 0), 0u);
  EXPECT_EQ(files, (std::vector<std::string>{"t.comp", "a.glsl"}));
  size_t count = 0;
  for (size_t p = src.find("float a()"); p != std::string::npos; p = src.find("float a()", p + 1))
    ++count;
  EXPECT_EQ(count, 1u);
}

TEST(ShaderLibrary, CompileErrorNamesFileLineAndNode) {
  test::gpu();
  ShaderDir d;
  test::writeText(d.dir.file("inc.glsl"),
                  "float ok() { return 1.0; }\nfloat bad() { return undefined_name; }\n");
  test::writeText(d.dir.file("t.comp"),
                  "layout(local_size_x = 1) in;\n#include \"inc.glsl\"\nvoid main() {}\n");
  gl::ShaderLibrary lib(d.dir.path().string());
  try {
    lib.compute("t.comp", {}, "mynode");
    FAIL() << "expected a compile error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("node 'mynode'"), std::string::npos) << what;
    EXPECT_NE(what.find((d.dir.path() / "inc.glsl").string() + ":2"), std::string::npos) << what;
  }
}

TEST(ShaderLibrary, ProgramsAreCachedByDefines) {
  test::gpu();
  ShaderDir d;
  test::writeText(d.dir.file("t.comp"),
                  "layout(local_size_x = 1) in;\nvoid main() { int x = N; }\n");
  gl::ShaderLibrary lib(d.dir.path().string());
  auto a = lib.compute("t.comp", {{"N", "1"}}, "n");
  auto b = lib.compute("t.comp", {{"N", "1"}}, "n");
  auto c = lib.compute("t.comp", {{"N", "2"}}, "n");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(lib.compileCount(), 2);
}

TEST(ShaderLibrary, GlslSamplingMirrorsTheCpu) {
  GpuServices& gpu = test::gpu();
  ShaderDir d;
  test::writeText(d.dir.file("t.comp"),
                  "#include \"common/sampling.glsl\"\n"
                  "layout(local_size_x = 8, local_size_y = 8) in;\n"
                  "layout(rgba32f, binding = 0) uniform image2D uOut;\n"
                  "void main() {\n"
                  "  ivec2 p = ivec2(gl_GlobalInvocationID.xy);\n"
                  "  float a = float(p.x) / 7.0;\n"
                  "  vec3 h = normalize(vec3(0.2, 0.3, 1.0));\n"
                  "  vec3 r = normalize(vec3(float(p.y) - 3.5, 1.0, -0.5));\n"
                  "  vec3 f = focusDirection(foldToHemisphere(r, h), h, a);\n"
                  "  imageStore(uOut, p, vec4(f, lobeWeight(dot(f, h), float(p.y) * 10.0)));\n"
                  "}\n");
  gl::ShaderLibrary lib(d.dir.path().string());
  auto prog = lib.compute("t.comp", {}, "mirror");
  auto tex = gl::Texture::create2D(GL_RGBA32F, 8, 8);
  glBindImageTexture(0, tex.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  gpu.dispatch2D(prog->id(), 8, 8);
  const test::Pixels px = test::readTexture(tex);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const glm::dvec3 h = glm::normalize(glm::dvec3(0.2, 0.3, 1.0));
      const glm::dvec3 r = glm::normalize(glm::dvec3(y - 3.5, 1.0, -0.5));
      const glm::dvec3 f = sampling::focusDirection(sampling::foldToHemisphere(r, h), h, x / 7.0);
      const double w = sampling::lobeWeight(glm::dot(f, h), y * 10.0);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(px.at(x, y)[c], f[c], 1e-5);
      EXPECT_NEAR(px.at(x, y)[3], w, 1e-4 * std::max(1.0, w));
    }
}
