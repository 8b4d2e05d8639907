#pragma once
// Compute shaders from shaders/, with `#include "common/x.glsl"` and per-graph defines.
// Programs are cached by (file, defines): a graph that uses a feature set once compiles once.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gl/objects.h"

namespace strata::gl {

using Defines = std::vector<std::pair<std::string, std::string>>;

class ShaderLibrary {
 public:
  // Search order: $STRATA_SHADER_DIR, then `dir`.
  explicit ShaderLibrary(std::string dir);

  // Throws Error naming the shader file and line and `requester` (the node that asked).
  std::shared_ptr<Program> compute(const std::string& file, const Defines& defines,
                                   const std::string& requester);

  // The expanded source, with includes and defines in place; exposed for tests.
  std::string expand(const std::string& file, const Defines& defines,
                     std::vector<std::string>& fileTable) const;

  int compileCount() const { return compiles_; }
  // "file|NAME=value|..." of every program compiled so far: what a graph made the GPU build.
  std::vector<std::string> compiledKeys() const;
  const std::string& directory() const { return dir_; }

 private:
  std::string readFile(const std::string& rel) const;
  void expandInto(const std::string& rel, std::string& out, std::vector<std::string>& files,
                  std::vector<std::string>& stack) const;

  std::string dir_;
  std::map<std::string, std::shared_ptr<Program>> cache_;
  int compiles_ = 0;
};

// Program uniforms by name; a missing uniform is ignored (the compiler may drop it).
void setUniform(GLuint program, const char* name, float v);
void setUniform(GLuint program, const char* name, int v);
void setUniform(GLuint program, const char* name, float x, float y);
void setUniform(GLuint program, const char* name, float x, float y, float z);
void setUniformArray(GLuint program, const char* name, const std::vector<float>& v);
void setUniformArray3(GLuint program, const char* name, const std::vector<float>& xyz);

}  // namespace strata::gl
