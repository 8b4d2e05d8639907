// GCC 12 at -O1 (the sanitizer build) warns falsely that <regex>'s std::function members may
// be used uninitialized; the pragma must come before the first header that brings them in.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "gl/shader_library.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "base/error.h"

namespace strata::gl {

ShaderLibrary::ShaderLibrary(std::string dir) {
  const char* env = std::getenv("STRATA_SHADER_DIR");
  dir_ = (env && *env) ? env : std::move(dir);
}

std::string ShaderLibrary::readFile(const std::string& rel) const {
  const std::string path = (std::filesystem::path(dir_) / rel).string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path + ": shader file not found (set STRATA_SHADER_DIR to the shaders/ folder)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void ShaderLibrary::expandInto(const std::string& rel, std::string& out,
                               std::vector<std::string>& files,
                               std::vector<std::string>& stack) const {
  if (std::find(files.begin(), files.end(), rel) != files.end()) return;  // include once
  if (std::find(stack.begin(), stack.end(), rel) != stack.end())
    throw Error(rel + ": circular #include");
  const int id = static_cast<int>(files.size());
  files.push_back(rel);
  stack.push_back(rel);
  std::istringstream in(readFile(rel));
  static const std::regex includeRe(R"(^\s*#\s*include\s+\"([^\"]+)\"\s*$)");
  std::string line;
  int lineNo = 0;
  out += "#line 1 " + std::to_string(id) + "\n";
  while (std::getline(in, line)) {
    ++lineNo;
    std::smatch m;
    if (std::regex_match(line, m, includeRe)) {
      expandInto(m[1].str(), out, files, stack);
      out += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(id) + "\n";
    } else if (line.rfind("#version", 0) == 0) {
      out += "\n";  // the version line is ours to place
    } else {
      out += line + "\n";
    }
  }
  stack.pop_back();
}

std::string ShaderLibrary::expand(const std::string& file, const Defines& defines,
                                  std::vector<std::string>& fileTable) const {
  std::string out = "#version 450 core\n";
  for (const auto& [k, v] : defines) out += "#define " + k + " " + v + "\n";
  std::vector<std::string> stack;
  expandInto(file, out, fileTable, stack);
  return out;
}

// Mesa and NVIDIA both prefix messages with "<source>:<line>(...)" or "<source>(<line>)".
static std::string mapLog(const std::string& log, const std::vector<std::string>& files,
                          const std::string& dir) {
  static const std::regex locRe(R"((\d+)[:\(](\d+)\)?)");
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, locRe) && m.position(0) == 0) {
      const size_t id = std::stoul(m[1].str());
      if (id < files.size()) {
        line = (std::filesystem::path(dir) / files[id]).string() + ":" + m[2].str() +
               line.substr(m.length(0));
      }
    }
    out += "  " + line + "\n";
  }
  return out;
}

std::shared_ptr<Program> ShaderLibrary::compute(const std::string& file, const Defines& defines,
                                                const std::string& requester) {
  std::string key = file;
  for (const auto& [k, v] : defines) key += "|" + k + "=" + v;
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;

  std::vector<std::string> files;
  const std::string src = expand(file, defines, files);
  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* p = src.c_str();
  glShaderSource(shader, 1, &p, nullptr);
  glCompileShader(shader);
  ++compiles_;
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  auto infoLog = [](GLuint obj, bool isProgram) {
    GLint len = 0;
    isProgram ? glGetProgramiv(obj, GL_INFO_LOG_LENGTH, &len)
              : glGetShaderiv(obj, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::max(len, 1), '\0');
    isProgram ? glGetProgramInfoLog(obj, len, nullptr, log.data())
              : glGetShaderInfoLog(obj, len, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    return log;
  };
  if (!ok) {
    const std::string log = infoLog(shader, false);
    glDeleteShader(shader);
    throw Error("node '" + requester + "': shader " + file + " failed to compile:\n" +
                mapLog(log, files, dir_));
  }
  auto program = std::make_shared<Program>(glCreateProgram());
  glAttachShader(program->id(), shader);
  glLinkProgram(program->id());
  glDeleteShader(shader);
  glGetProgramiv(program->id(), GL_LINK_STATUS, &ok);
  if (!ok)
    throw Error("node '" + requester + "': shader " + file + " failed to link:\n" +
                mapLog(infoLog(program->id(), true), files, dir_));
  cache_[key] = program;
  return program;
}

std::vector<std::string> ShaderLibrary::compiledKeys() const {
  std::vector<std::string> keys;
  for (const auto& [k, program] : cache_) keys.push_back(k);
  return keys;
}

void setUniform(GLuint p, const char* n, float v) {
  glProgramUniform1f(p, glGetUniformLocation(p, n), v);
}
void setUniform(GLuint p, const char* n, int v) {
  glProgramUniform1i(p, glGetUniformLocation(p, n), v);
}
void setUniform(GLuint p, const char* n, float x, float y) {
  glProgramUniform2f(p, glGetUniformLocation(p, n), x, y);
}
void setUniform(GLuint p, const char* n, float x, float y, float z) {
  glProgramUniform3f(p, glGetUniformLocation(p, n), x, y, z);
}
void setUniformArray(GLuint p, const char* n, const std::vector<float>& v) {
  glProgramUniform1fv(p, glGetUniformLocation(p, n), static_cast<GLsizei>(v.size()), v.data());
}
void setUniformArray3(GLuint p, const char* n, const std::vector<float>& v) {
  glProgramUniform3fv(p, glGetUniformLocation(p, n), static_cast<GLsizei>(v.size() / 3), v.data());
}

}  // namespace strata::gl
