#include "gl/loop_probe.h"

#include <epoxy/gl.h>

#include "base/error.h"
#include "gl/objects.h"

namespace strata::gl {

namespace {

// The target comes from the buffer, so no compiler can unroll or fold the loop's trip count.
constexpr const char* kProbe = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Probe { uint target; uint count; };
void main() {
  uint n = 0u;
  for (uint i = 0u; i < target; ++i) n += 1u;
  count = n;
}
)";

constexpr GLuint kTarget = 1u << 20;

}  // namespace

int64_t probeLoopLimit() {
  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  glShaderSource(shader, 1, &kProbe, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  const GLuint program = glCreateProgram();
  glAttachShader(program, shader);
  glLinkProgram(program);
  glDeleteShader(shader);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!ok || !linked) {
    glDeleteProgram(program);
    throw Error("the loop-limit probe shader did not compile on this driver");
  }
  GLuint buffer = 0;
  glCreateBuffers(1, &buffer);
  const GLuint init[2] = {kTarget, 0};
  glNamedBufferStorage(buffer, sizeof init, init, 0);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer);
  glUseProgram(program);
  glDispatchCompute(1, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint out[2] = {0, 0};
  glGetNamedBufferSubData(buffer, 0, sizeof out, out);
  glUseProgram(0);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
  glDeleteBuffers(1, &buffer);
  glDeleteProgram(program);
  return out[1] < kTarget ? int64_t(out[1]) : 0;
}

}  // namespace strata::gl
