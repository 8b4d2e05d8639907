#pragma once
// ITK's output window (and what its libraries — MetaIO, NrrdIO, GDCM — print on std::cerr)
// routed into strata's diagnostics while one file is read: nothing reaches the terminal
// unprefixed, and every message is tied to the file it is about. Which messages are errors and
// which are warnings about sound data: classifyItkMessage (volume_headers.h).
#include <sstream>
#include <string>
#include <vector>

namespace strata::io {

struct ItkMessage {
  bool error = false;  // ITK called it an error, or classifyItkMessage says the data is unsound
  std::string text;    // without ITK's "WARNING: In file, line" prefix
};

// While alive, ITK's messages on this thread are collected instead of printed. Scopes do not
// nest. Throws nothing.
class ItkMessageScope {
 public:
  ItkMessageScope();
  ~ItkMessageScope();
  ItkMessageScope(const ItkMessageScope&) = delete;
  ItkMessageScope& operator=(const ItkMessageScope&) = delete;

  // What was said so far, std::cerr output included; clears it.
  std::vector<ItkMessage> take();
  void add(bool error, const std::string& text);

 private:
  std::vector<ItkMessage> messages_;
  std::stringstream cerr_;
  std::streambuf* savedCerr_ = nullptr;
};

// Throws Error "PATH: ITK: message" for the first error; returns the warnings as
// "PATH: ITK: message".
std::vector<std::string> checkItkMessages(ItkMessageScope& scope, const std::string& path);

}  // namespace strata::io
