#include "sample_counter.h"

namespace strata::nodes {

void SampleCounter::reset() {
  if (!buffer_) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    buffer_ = gl::Buffer(id);
    glNamedBufferStorage(id, 4 * sizeof(GLuint), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  const GLuint zero[4] = {0, 0, 0, 0};
  glNamedBufferSubData(buffer_.id(), 0, sizeof zero, zero);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer_.id());
}

uint64_t SampleCounter::read(int index) const {
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint words[4] = {0, 0, 0, 0};  // low words of samples and rays, then their high words
  glGetNamedBufferSubData(buffer_.id(), 0, sizeof words, words);
  return uint64_t(words[index]) | uint64_t(words[2 + index]) << 32;
}

}  // namespace strata::nodes
