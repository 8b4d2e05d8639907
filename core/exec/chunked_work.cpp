#include "exec/chunked_work.h"

#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>

#include "gl/shader_library.h"

namespace strata {

namespace {

// Image unit and storage-buffer binding common/work.glsl declares.
constexpr GLuint kStateUnit = 7;
constexpr GLuint kCutBinding = 7;

std::string driverLimitText(int64_t limit) {
  return limit > 0 ? std::to_string(limit) + " loop passes per invocation" : "none found";
}

}  // namespace

void ChunkedWork::run(ExecContext& ctx, GLuint program, const WorkShape& shape,
                      const std::function<void()>& beforeAttempt) {
  const RunSettings& rs = ctx.run();
  const int64_t limit = ctx.gpu().loopLimit();
  if (shape.samples > std::numeric_limits<int32_t>::max())
    ctx.fail("asks for " + std::to_string(shape.samples) +
             " samples per pixel in one pass, more than 2^31 − 1: lower its counts and render "
             "more passes instead");
  WorkBudget budget = rs.clampWorkToDriver ? effectiveBudget(rs.work, limit) : rs.work;

  if (!cuts_) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    cuts_ = gl::Buffer(id);
    glNamedBufferStorage(id, sizeof(GLuint), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }

  // The rest of a frame a time slice suspended, when this call asks for the same frame.
  if (resumeAt_ > 0 && resumeKey_ == ctx.frameKey() && shape.samples == plan_.chunks.back().end) {
    const size_t first = resumeAt_;
    resumeAt_ = 0;
    bindState(ctx);
    bindCuts(false);
    if (attempt(ctx, program, shape.samples, first)) return;
    budget.loopPasses = std::max<int64_t>(1, plan_.passesPerInvocation / 2);
  } else {
    resumeAt_ = 0;
    attempts_ = 0;
  }
  for (;;) {
    plan_ = planWork(shape, budget);
    ++attempts_;
    bindState(ctx);
    if (beforeAttempt) beforeAttempt();
    bindCuts(true);
    if (attempt(ctx, program, shape.samples, 0)) return;
    if (!rs.splitCutWork || plan_.samplesPerChunk == 1) {
      const std::string sample = shape.sampleText.empty() ? "a sample" : shape.sampleText;
      ctx.fail("the driver cut its work short: invocations ran out of the loop limit (" +
               driverLimitText(limit) + ") in chunks of " + std::to_string(plan_.samplesPerChunk) +
               " of its " + std::to_string(shape.samples) + " samples per pixel (" + sample +
               " costs up to " + std::to_string(shape.passesPerSample) +
               " loop passes, the chunk up to " + std::to_string(plan_.passesPerInvocation) + ")" +
               (plan_.samplesPerChunk == 1
                    ? ", and one sample per chunk is as small as chunks get: make a sample "
                      "cheaper (a longer step, fewer steps or secondary rays)"
                    : "") +
               "; no image was written");
    }
    // Half the loop passes per invocation, and the frame from its start.
    budget.loopPasses = std::max<int64_t>(1, plan_.passesPerInvocation / 2);
  }
}

void ChunkedWork::bindCuts(bool zero) {
  if (zero) {
    const GLuint none = 0;
    glNamedBufferSubData(cuts_.id(), 0, sizeof none, &none);
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kCutBinding, cuts_.id());
}

void ChunkedWork::bindState(ExecContext& ctx) {
  // Partial sums are kept only where a tile's samples come in more than one chunk, and then
  // for one tile: the chunks run tile by tile.
  if (slots_ == 0 || plan_.chunks.empty() || plan_.samplesPerChunk >= plan_.chunks.back().end)
    return;
  const int w = plan_.tileWidth, h = plan_.tileHeight;
  if (!state_ || state_->width() != w || state_->height() != h) {
    state_ = std::make_unique<gl::Texture>(gl::Texture::create3D(GL_RGBA32F, w, h, slots_));
    ctx.gpu().countTexture();
  }
  glBindImageTexture(kStateUnit, state_->id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
}

bool ChunkedWork::attempt(ExecContext& ctx, GLuint program, int64_t samples, size_t first) {
  WorkObserver* observer = ctx.run().observer;
  const int64_t total = int64_t(plan_.chunks.size());
  // With an observer, a fence per chunk tells how far the GPU is; two chunks stay queued so it
  // never waits for the host.
  std::deque<GLsync> inFlight;
  int64_t done = 0;  // chunks finished, for the observer
  auto retire = [&](size_t keep) {
    while (inFlight.size() > keep) {
      glClientWaitSync(inFlight.front(), GL_SYNC_FLUSH_COMMANDS_BIT, GLuint64(-1));
      glDeleteSync(inFlight.front());
      inFlight.pop_front();
      observer->progress(ctx.id(), ++done, total);
    }
  };
  const auto sliceEnd = ctx.sliceEnd();
  const bool sliced = sliceEnd != std::chrono::steady_clock::time_point{};
  glUseProgram(program);
  gl::setUniform(program, "uChunkSamples", int(samples));
  gl::setUniform(program, "uWorkCanary", 2);
  done = int64_t(first);
  for (size_t i = first; i < plan_.chunks.size(); ++i) {
    const WorkChunk& c = plan_.chunks[i];
    gl::setUniform(program, "uChunkBegin", int(c.begin));
    gl::setUniform(program, "uChunkEnd", int(c.end));
    glProgramUniform2i(program, glGetUniformLocation(program, "uTileOrigin"), c.x0, c.y0);
    glProgramUniform2i(program, glGetUniformLocation(program, "uTileSize"), c.width, c.height);
    glDispatchCompute(GLuint(c.width + 7) / 8, GLuint(c.height + 7) / 8, 1);
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    ++ctx.gpu().counters().dispatches;
    if (observer) {
      inFlight.push_back(glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0));
      retire(sliced ? 0 : 2);
      if (observer->cancelled()) {
        retire(0);
        throw Cancelled("node '" + ctx.id() + "': stopped after " + std::to_string(done) + " of " +
                        std::to_string(total) + " chunks; nothing was written");
      }
    } else if (sliced) {
      glFinish();  // the slice is GPU time: know it has been spent
    }
    if (sliced && i + 1 < plan_.chunks.size() && std::chrono::steady_clock::now() >= sliceEnd) {
      resumeKey_ = ctx.frameKey();
      resumeAt_ = i + 1;
      throw Suspended(int64_t(i + 1), total);
    }
  }
  if (observer) retire(0);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint cut = 0;
  glGetNamedBufferSubData(cuts_.id(), 0, sizeof cut, &cut);
  return cut == 0;
}

}  // namespace strata
