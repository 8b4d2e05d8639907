#pragma once
// Move-only owners of GL names: a GL object lives exactly as long as its C++ owner.
#include <epoxy/gl.h>

#include <utility>
#include <vector>

namespace strata::gl {

template <typename Deleter>
class Name {
 public:
  Name() = default;
  explicit Name(GLuint id) : id_(id) {}
  ~Name() { reset(); }
  Name(Name&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Name(const Name&) = delete;
  Name& operator=(const Name&) = delete;
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Deleter{}(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct TextureDeleter {
  void operator()(GLuint id) const { glDeleteTextures(1, &id); }
};
struct BufferDeleter {
  void operator()(GLuint id) const { glDeleteBuffers(1, &id); }
};
struct ProgramDeleter {
  void operator()(GLuint id) const { glDeleteProgram(id); }
};
struct QueryDeleter {
  void operator()(GLuint id) const { glDeleteQueries(1, &id); }
};

// A 1D, 2D or 3D texture with immutable storage.
class Texture {
 public:
  static Texture create1D(GLenum internalFormat, int w);
  static Texture create2D(GLenum internalFormat, int w, int h);
  static Texture create3D(GLenum internalFormat, int w, int h, int d);
  GLuint id() const { return name_.id(); }
  GLenum target() const { return target_; }
  GLenum format() const { return format_; }
  int width() const { return w_; }
  int height() const { return h_; }
  int depth() const { return d_; }
  void setFilter(GLenum minMag, GLenum wrap) const;
  // Level 0 as RGBA floats, row 0 first (waits for the GPU).
  std::vector<float> readRgba() const;

 private:
  Name<TextureDeleter> name_;
  GLenum target_ = 0, format_ = 0;
  int w_ = 0, h_ = 0, d_ = 0;
};

using Buffer = Name<BufferDeleter>;
using Program = Name<ProgramDeleter>;

// GPU time of one node's work from two GL_TIMESTAMP queries, read after the frame so nothing
// stalls mid-frame. Timestamps rather than GL_TIME_ELAPSED: llvmpipe reports zero elapsed
// time for compute dispatches but timestamps them correctly.
class TimerQuery {
 public:
  TimerQuery();
  void begin() const { glQueryCounter(begin_.id(), GL_TIMESTAMP); }
  void end() const { glQueryCounter(end_.id(), GL_TIMESTAMP); }
  double milliseconds() const;  // waits for the result

 private:
  Name<QueryDeleter> begin_, end_;
};

}  // namespace strata::gl
