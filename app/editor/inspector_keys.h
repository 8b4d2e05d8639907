#pragma once
// The key button beside every value the shot can key (numbers, vectors, colours) and what an
// edit of a keyed value does. After Effects' rule, which Blender's auto-keying shares: once a
// value is animated, changing it sets a key on the current frame (a slider drag is one undo
// step); a value that is not animated is edited as before. The button keys the value as it is
// on this frame, or removes the key on this frame. A Camera whose pose is keyed as a whole
// (`cam.pose`) keys its azimuth, elevation, distance and target into that track.
#include <string>

#include "editor/editor_context.h"

namespace strata::editor {

struct KeyState {
  std::string track;      // the track that keys the value, or the name a new one gets
  bool animated = false;  // the track exists
  bool onFrame = false;   // it has a key on the current frame
  std::string camera;     // a pose track's Camera ("" for a value track)
};

// `t` is the value, `newName` the track name a first key gives it.
KeyState keyState(const EditorContext& ctx, const GraphEditor::Target& t,
                  const std::string& newName);
// Draws the button (◇ free, ◆ keyed on this frame, yellow when animated); true when clicked.
bool keyButton(const KeyState& k, const std::string& mark);
// The button's click: a key with `yamlValue` (the value as this frame shows it), or the key
// on this frame removed.
void toggleKey(EditorContext& ctx, const KeyState& k, const std::string& param,
               const std::string& yamlValue);
// An edit of an animated value: the key on the current frame takes `yamlValue`.
void setKeyedValue(EditorContext& ctx, const KeyState& k, const std::string& param,
                   const std::string& yamlValue);

}  // namespace strata::editor
