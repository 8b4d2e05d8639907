#include "gl/objects.h"

#include <algorithm>

namespace strata::gl {

std::vector<float> Texture::readRgba() const {
  std::vector<float> px(size_t(w_) * std::max(h_, 1) * std::max(d_, 1) * 4);
  glGetTextureImage(id(), 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(px.size() * sizeof(float)),
                    px.data());
  return px;
}

static GLuint newTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return id;
}

Texture Texture::create1D(GLenum internalFormat, int w) {
  Texture t;
  t.name_ = Name<TextureDeleter>(newTexture(GL_TEXTURE_1D));
  t.target_ = GL_TEXTURE_1D;
  t.format_ = internalFormat;
  t.w_ = w;
  t.h_ = t.d_ = 1;
  glTextureStorage1D(t.id(), 1, internalFormat, w);
  t.setFilter(GL_LINEAR, GL_CLAMP_TO_EDGE);
  return t;
}

Texture Texture::create2D(GLenum internalFormat, int w, int h) {
  Texture t;
  t.name_ = Name<TextureDeleter>(newTexture(GL_TEXTURE_2D));
  t.target_ = GL_TEXTURE_2D;
  t.format_ = internalFormat;
  t.w_ = w;
  t.h_ = h;
  t.d_ = 1;
  glTextureStorage2D(t.id(), 1, internalFormat, w, h);
  t.setFilter(GL_NEAREST, GL_CLAMP_TO_EDGE);
  return t;
}

Texture Texture::create3D(GLenum internalFormat, int w, int h, int d) {
  Texture t;
  t.name_ = Name<TextureDeleter>(newTexture(GL_TEXTURE_3D));
  t.target_ = GL_TEXTURE_3D;
  t.format_ = internalFormat;
  t.w_ = w;
  t.h_ = h;
  t.d_ = d;
  glTextureStorage3D(t.id(), 1, internalFormat, w, h, d);
  t.setFilter(GL_LINEAR, GL_CLAMP_TO_EDGE);
  return t;
}

void Texture::setFilter(GLenum minMag, GLenum wrap) const {
  glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER, minMag);
  glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, minMag);
  glTextureParameteri(id(), GL_TEXTURE_WRAP_S, wrap);
  glTextureParameteri(id(), GL_TEXTURE_WRAP_T, wrap);
  glTextureParameteri(id(), GL_TEXTURE_WRAP_R, wrap);
}

TimerQuery::TimerQuery() {
  GLuint ids[2] = {0, 0};
  glCreateQueries(GL_TIMESTAMP, 2, ids);
  begin_ = Name<QueryDeleter>(ids[0]);
  end_ = Name<QueryDeleter>(ids[1]);
}

double TimerQuery::milliseconds() const {
  GLuint64 t0 = 0, t1 = 0;
  glGetQueryObjectui64v(begin_.id(), GL_QUERY_RESULT, &t0);
  glGetQueryObjectui64v(end_.id(), GL_QUERY_RESULT, &t1);
  return t1 > t0 ? static_cast<double>(t1 - t0) * 1e-6 : 0.0;
}

}  // namespace strata::gl
