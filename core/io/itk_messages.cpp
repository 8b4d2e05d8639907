#include "io/itk_messages.h"

#include <itkObjectFactory.h>
#include <itkOutputWindow.h>

#include <iostream>
#include <mutex>

#include "base/error.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

thread_local ItkMessageScope* current = nullptr;

// "WARNING: In /build/.../itkNiftiImageIO.cxx, line 123\nNiftiImageIO (0x55d0): text\n\n"
// → "text"; anything else is kept as it is, trimmed.
std::string clean(const std::string& raw) {
  std::string t = raw;
  if (t.rfind("WARNING: In ", 0) == 0 || t.rfind("ERROR: In ", 0) == 0) {
    const auto nl = t.find('\n');
    if (nl != std::string::npos) t = t.substr(nl + 1);
    const auto obj = t.find("): ");
    if (obj != std::string::npos && obj < 80) t = t.substr(obj + 3);
  }
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ' || t.back() == '\r')) t.pop_back();
  while (!t.empty() && (t.front() == '\n' || t.front() == ' ')) t.erase(t.begin());
  for (auto& c : t)
    if (c == '\n') c = ' ';
  return t;
}

class Window : public itk::OutputWindow {
 public:
  using Self = Window;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  void DisplayText(const char* t) override { route(false, t); }
  void DisplayErrorText(const char* t) override { route(true, t); }
  void DisplayWarningText(const char* t) override { route(false, t); }
  void DisplayGenericOutputText(const char* t) override { route(false, t); }
  void DisplayDebugText(const char*) override {}

 private:
  static void route(bool error, const char* t) {
    if (current) {
      current->add(error, t ? t : "");
    } else {
      // Outside a read (should not happen): still prefixed, so the terminal knows who spoke.
      std::fprintf(stderr, "strata: ITK: %s\n", clean(t ? t : "").c_str());
    }
  }
};

void installWindow() {
  static std::once_flag once;
  std::call_once(once, [] { itk::OutputWindow::SetInstance(Window::New()); });
}

}  // namespace

ItkMessageScope::ItkMessageScope() {
  installWindow();
  current = this;
  std::cerr.flush();
  savedCerr_ = std::cerr.rdbuf(cerr_.rdbuf());
}

ItkMessageScope::~ItkMessageScope() {
  std::cerr.rdbuf(savedCerr_);
  if (current == this) current = nullptr;
}

void ItkMessageScope::add(bool error, const std::string& text) {
  const std::string t = clean(text);
  if (!t.empty()) messages_.push_back({error, t});
}

std::vector<ItkMessage> ItkMessageScope::take() {
  std::string line;
  while (std::getline(cerr_, line))
    if (!clean(line).empty()) messages_.push_back({false, clean(line)});
  cerr_.clear();
  cerr_.str("");
  auto m = std::move(messages_);
  messages_.clear();
  return m;
}

std::vector<std::string> checkItkMessages(ItkMessageScope& scope, const std::string& path) {
  std::vector<std::string> warnings;
  for (const auto& m : scope.take()) {
    if (m.error || classifyItkMessage(m.text) == ItkSeverity::Error)
      throw Error(path + ": ITK: " + m.text);
    warnings.push_back(path + ": ITK: " + m.text);
  }
  return warnings;
}

}  // namespace strata::io
