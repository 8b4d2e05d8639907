#include "sample_counter.h"

namespace strata::nodes {

void SampleCounter::reset() {
  if (!buffer_) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    buffer_ = gl::Buffer(id);
    glNamedBufferStorage(id, 2 * sizeof(GLuint), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  const GLuint zero[2] = {0, 0};
  glNamedBufferSubData(buffer_.id(), 0, sizeof zero, zero);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer_.id());
}

uint32_t SampleCounter::read(int index) const {
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint value = 0;
  glGetNamedBufferSubData(buffer_.id(), index * sizeof(GLuint), sizeof value, &value);
  return value;
}

}  // namespace strata::nodes
