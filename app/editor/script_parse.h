#pragma once
// The editor's script language, parsed without ImGui or a window: the player (script.h) plays
// what this returns, and the fuzzer (tests/fuzz/) builds this file alone. Every argument is
// checked here, at its line, so a script never fails half-way through on a typo.
//
//   move TARGET              glide the mouse there
//   click TARGET [BUTTON]    left, right or middle
//   double-click TARGET
//   drag FROM TO [BUTTON]    press at FROM, glide to TO, release
//   scroll TARGET AMOUNT     the wheel, in notches (positive: away from the user)
//   key CHORD                ctrl+s, ctrl+shift+z, delete, enter, escape, f, ...
//   type TEXT                characters into the focused field
//   wait FRAMES
//   settle [FRAMES]          until the viewport shows the current graph (default limit 600)
//   screenshot PATH [TARGET] the window, or one marked rectangle of it, as PNG
//   expect-ran ID...         the last update that ran anything ran exactly these nodes
//                            (fails the script otherwise)
//   crash                    exit at once without cleanup (tests crash recovery)
// Lines starting with # are comments.
//
// A TARGET is a name the editor marks on screen ("out:hit.hit", "comp.layers.1.gain"),
// optionally with a position inside its rectangle (@0.25,0.5, fractions in [0, 1]) and a pixel
// offset (+10,-4); or an absolute window position @x,y.
#include <optional>
#include <string>
#include <vector>

namespace strata::editor {

struct ScriptTarget {
  std::string name;            // empty: an absolute position
  float fx = 0.5f, fy = 0.5f;  // inside the rectangle, or the absolute position
  float dx = 0, dy = 0;        // pixels added after
  std::string text;            // as written, for messages
};

struct ScriptStep {
  int line = 0;
  std::string verb;
  std::vector<std::string> args;      // as written
  std::vector<ScriptTarget> targets;  // move, click, double-click, drag (2), scroll, screenshot
  int button = 0;                     // 0 left, 1 right, 2 middle
  std::vector<int> keys;              // key: GLFW key codes
  int frames = 0;                     // wait, settle
  float amount = 0;                   // scroll
  std::string text;                   // type: the characters; screenshot: the path
};

// Throws Error "FILE:LINE: what is wrong" for an unknown command, a wrong argument count, a
// malformed target, chord, button or number.
std::vector<ScriptStep> parseScript(const std::string& text, const std::string& file);

// Each returns nullopt (or false) when the text is malformed.
std::optional<ScriptTarget> parseTarget(const std::string& text);
bool parseChord(const std::string& chord, std::vector<int>& keys);
int parseButton(const std::string& name);  // -1 when not left, right or middle

}  // namespace strata::editor
