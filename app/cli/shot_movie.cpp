#include "cli/shot_movie.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

extern char** environ;

namespace strata::app {

namespace {

// ffmpeg on PATH, or "".
std::string findFfmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / "ffmpeg";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// The concat demuxer's list: each frame for step/fps seconds.
std::string concatList(const std::vector<std::string>& frames, double seconds) {
  auto quoted = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string t = "ffconcat version 1.0\n";
  char d[64];
  std::snprintf(d, sizeof d, "duration %.9g\n", seconds);
  for (const auto& f : frames) t += "file " + quoted(fs::absolute(f).string()) + "\n" + d;
  return t;
}

int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

MovieResult writeShotMovie(const std::vector<std::string>& frames, double fps, int64_t step,
                           const std::string& out) {
  if (frames.size() < 2) return {false, "no MP4 preview: it needs two frames or more"};
  const std::string ffmpeg = findFfmpeg();
  if (ffmpeg.empty())
    return {false, "no MP4 preview: ffmpeg is not on PATH (apt-get install ffmpeg)"};
  const std::string list = out + ".ffconcat", partial = out + ".partial";
  {
    std::ofstream f(list);
    f << concatList(frames, double(step) / fps);
    if (!f) return {false, "no MP4 preview: cannot write " + list};
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.9g", fps / double(step));
  // Each input frame is one output frame (its timestamps renumbered at the rate: the concat
  // list's durations round to microseconds, which at 60 fps dropped and doubled frames), and
  // even sizes for yuv420p.
  const std::string filter =
      std::string("settb=1/") + rate + ",setpts=N,pad=ceil(iw/2)*2:ceil(ih/2)*2";
  const std::vector<std::string> args = {
      ffmpeg,       "-hide_banner", "-loglevel", "error",   "-nostdin", "-y",      "-f",
      "concat",     "-safe",        "0",         "-i",      list,       "-vf",     filter,
      "-r",         rate,           "-c:v",      "libx264", "-pix_fmt", "yuv420p", "-movflags",
      "+faststart", "-f",           "mp4",       partial};
  const int status = run(args);
  std::error_code ec;
  fs::remove(list, ec);
  if (status != 0) {
    fs::remove(partial, ec);
    return {false, "no MP4 preview: ffmpeg failed (exit " + std::to_string(status) + ")"};
  }
  fs::rename(partial, out, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(partial, ec);
    return {false, "no MP4 preview: cannot rename " + partial + ": " + why};
  }
  char what[64];
  std::snprintf(what, sizeof what, " (%zu frames at %s fps)", frames.size(), rate);
  return {true, "wrote " + out + what};
}

}  // namespace strata::app
