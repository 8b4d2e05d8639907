#pragma once
// The editor's log: errors from loading, compiling, running and saving, and what was done.
// Script runs echo it to stderr so a failing test shows why.
#include <string>
#include <vector>

namespace strata::editor {

enum class LogLevel { Info, Warning, Error };

class Log {
 public:
  void add(LogLevel level, const std::string& text);
  void info(const std::string& t) { add(LogLevel::Info, t); }
  void error(const std::string& t) { add(LogLevel::Error, t); }
  void setEcho(bool on) { echo_ = on; }
  void draw();  // the panel's contents, inside an ImGui window

  struct Entry {
    LogLevel level;
    std::string time, text;
  };
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
  bool echo_ = false;
  bool scrollToEnd_ = false;
};

}  // namespace strata::editor
