#include "editor/timeline.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "editor/ui_marks.h"
#include "graph/animation_edit.h"

namespace strata::editor {

namespace {

constexpr float kLabelWidth = 190, kRowHeight = 20, kRulerHeight = 22;
const char* kInterps[] = {"constant", "linear", "bezier", "catmull-rom"};
const char* kEases[] = {"none", "in", "out", "in-out"};

}  // namespace

int64_t clampFrame(const Graph& g, int64_t frame) {
  if (!g.animation) return 1;
  return std::clamp(frame, g.animation->first, g.animation->last);
}

float Timeline::xOf(double frame, float x0, float width) const {
  const double span = std::max<double>(1, double(last_ - first_));
  return x0 + float((frame - double(first_)) / span) * width;
}

int64_t Timeline::frameAt(float x, float x0, float width) const {
  const double span = std::max<double>(1, double(last_ - first_));
  const double f = double(first_) + double(x - x0) / std::max(1.0f, width) * span;
  return std::clamp<int64_t>(int64_t(std::llround(f)), first_, last_);
}

void Timeline::togglePlay(EditorContext& ctx) {
  if (!ctx.edit.graph().animation) return;
  playing_ = !playing_;
  sincePlayed_ = 0;
  if (!playing_) ctx.log.info("paused at frame " + std::to_string(ctx.frame));
}

void Timeline::tick(EditorContext& ctx, double seconds) {
  ctx.frame = clampFrame(ctx.edit.graph(), ctx.frame);
  if (!playing_ || !ctx.edit.graph().animation) {
    playing_ = false;
    return;
  }
  sincePlayed_ += seconds;
  if (sincePlayed_ * ctx.edit.graph().animation->fps < 1) return;
  sincePlayed_ = 0;
  const auto& a = *ctx.edit.graph().animation;
  ctx.frame = ctx.frame >= a.last ? a.first : ctx.frame + 1;  // a shot loops while it plays
}

void Timeline::step(EditorContext& ctx, int64_t by) {
  ctx.frame = clampFrame(ctx.edit.graph(), ctx.frame + by);
}

void Timeline::jump(EditorContext& ctx, bool toLast) {
  if (const auto& a = ctx.edit.graph().animation) ctx.frame = toLast ? a->last : a->first;
}

bool Timeline::deleteSelectedKey(EditorContext& ctx) {
  if (!hovered_) return false;
  if (selTrack_.empty()) return true;  // over the timeline, Delete never reaches the nodes
  if (ctx.ok(ctx.edit.removeKey(selTrack_, selFrame_)))
    ctx.log.info("key " + selTrack_ + " @ " + std::to_string(selFrame_) + " deleted");
  selTrack_.clear();
  return true;
}

void Timeline::controls(EditorContext& ctx) {
  const auto& a = *ctx.edit.graph().animation;
  if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(60, 0))) togglePlay(ctx);
  marks().markLastItem("timeline.play");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Space; Left/Right step a frame, Home/End");
  ImGui::SameLine();
  int frame = int(ctx.frame);
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("frame", &frame)) ctx.frame = clampFrame(ctx.edit.graph(), frame);
  marks().markLastItem("timeline.frame");
  // The range and rate apply when a field is left, so typing "120" is not 1, 12, 120.
  if (!ImGui::IsAnyItemActive()) {
    editFirst_ = int(a.first);
    editLast_ = int(a.last);
    editFps_ = a.fps;
  }
  bool commit = false;
  ImGui::SameLine(0, 24);
  ImGui::SetNextItemWidth(70);
  ImGui::InputInt("first", &editFirst_, 0);
  marks().markLastItem("timeline.first");
  commit |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  ImGui::InputInt("last", &editLast_, 0);
  marks().markLastItem("timeline.last");
  commit |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60);
  ImGui::InputDouble("fps", &editFps_, 0, 0, "%g");
  marks().markLastItem("timeline.fps");
  commit |= ImGui::IsItemDeactivatedAfterEdit();
  if (commit) ctx.ok(ctx.edit.setShotFrames(editFirst_, editLast_, editFps_));
  ImGui::SameLine(0, 24);
  ImGui::TextDisabled("%.2f s of %.2f", double(ctx.frame - a.first) / a.fps,
                      double(a.last - a.first + 1) / a.fps);
}

void Timeline::ruler(EditorContext& ctx, float x0, float width) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGui::SetCursorScreenPos(ImVec2(x0, at.y));
  ImGui::InvisibleButton("##ruler", ImVec2(width, kRulerHeight));
  marks().markLastItem("timeline.ruler");
  if (ImGui::IsItemActive()) ctx.frame = frameAt(ImGui::GetIO().MousePos.x, x0, width);
  dl->AddRectFilled(ImVec2(x0, at.y), ImVec2(x0 + width, at.y + kRulerHeight),
                    IM_COL32(40, 40, 46, 255));
  // A tick every 1, 2, 5, 10, ... frames, at least 40 px apart, labelled.
  const double span = std::max<double>(1, double(last_ - first_));
  int64_t every = 1;
  for (int64_t m : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 10000, 100000})
    if (width / span * double(m) >= 40) {
      every = m;
      break;
    }
  auto tick = [&](int64_t f) {
    const float x = xOf(double(f), x0, width);
    dl->AddLine(ImVec2(x, at.y + kRulerHeight - 6), ImVec2(x, at.y + kRulerHeight),
                IM_COL32(150, 150, 160, 255));
    dl->AddText(ImVec2(x + 2, at.y + 2), IM_COL32(150, 150, 160, 255), std::to_string(f).c_str());
  };
  tick(first_);  // the first frame is always labelled, then round numbers clear of it
  for (int64_t f = (first_ / every + 1) * every; f <= last_; f += every)
    if (xOf(double(f), x0, width) - xOf(double(first_), x0, width) >= 30) tick(f);
}

void Timeline::trackRow(EditorContext& ctx, const std::string& track, float x0, float width) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  // The name, cut at its column (a layer's track name can be long); the tooltip has it whole.
  ImGui::PushClipRect(at, ImVec2(x0 - 10, at.y + kRowHeight), true);
  ImGui::TextUnformatted(track.c_str());
  ImGui::PopClipRect();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", track.c_str());
  const float cy = at.y + kRowHeight * 0.5f;
  dl->AddLine(ImVec2(x0, cy), ImVec2(x0 + width, cy), IM_COL32(70, 70, 78, 255));
  const auto keys = trackKeys(ctx.edit.graph(), track);
  for (size_t ki = 0; ki < keys.size(); ++ki) {
    const auto& k = keys[ki];
    const int64_t frame = int64_t(std::llround(k.frame));
    const std::string name = "timeline.key:" + track + ":" + std::to_string(frame);
    const bool dragging = dragTrack_ == track && dragFrom_ == frame;
    const float x = xOf(double(dragging ? dragTo_ : frame), x0, width);
    ImGui::SetCursorScreenPos(ImVec2(x - 6, cy - 8));
    ImGui::PushID(int(ki));  // two keys the file put within a frame draw on one
    ImGui::InvisibleButton(name.c_str(), ImVec2(12, 16));
    ImGui::PopID();
    marks().markLastItem(name);
    if (ImGui::IsItemActivated()) {
      selTrack_ = track;
      selFrame_ = frame;
      dragTrack_ = track;
      dragFrom_ = dragTo_ = frame;
    }
    // By how far the mouse moved, once it is a drag: a click off the diamond's centre moves
    // nothing.
    if (ImGui::IsItemActive() && dragTrack_ == track && dragFrom_ == frame &&
        ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      const double span = std::max<double>(1, double(last_ - first_));
      const float moved = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left).x;
      dragTo_ = std::clamp<int64_t>(
          dragFrom_ + int64_t(std::llround(double(moved) * span / std::max(1.0f, width))), first_,
          last_);
    }
    if (ImGui::IsItemDeactivated() && dragTrack_ == track && dragFrom_ == frame) {
      if (dragTo_ != dragFrom_ && ctx.ok(ctx.edit.moveKey(track, dragFrom_, dragTo_)))
        selFrame_ = dragTo_;
      dragTrack_.clear();
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
      selTrack_ = track;
      selFrame_ = frame;
      ImGui::OpenPopup("##keymenu");
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s at frame %lld: %s%s%s", track.c_str(), (long long)frame,
                        k.interp.c_str(), k.ease == "none" ? "" : ", ease ",
                        k.ease == "none" ? "" : k.ease.c_str());
    const bool selected = selTrack_ == track && selFrame_ == frame;
    const ImU32 fill = selected ? IM_COL32(255, 170, 60, 255) : IM_COL32(220, 220, 225, 255);
    const ImVec2 p[4] = {ImVec2(x, cy - 6), ImVec2(x + 6, cy), ImVec2(x, cy + 6),
                         ImVec2(x - 6, cy)};
    if (k.interp == "constant")
      dl->AddRectFilled(ImVec2(x - 5, cy - 5), ImVec2(x + 5, cy + 5), fill);
    else
      dl->AddConvexPolyFilled(p, 4, fill);
  }
  ImGui::SetCursorScreenPos(ImVec2(at.x, at.y + kRowHeight));
}

void Timeline::keyMenu(EditorContext& ctx) {
  if (!ImGui::BeginPopup("##keymenu")) return;
  ImGui::TextDisabled("%s @ %lld", selTrack_.c_str(), (long long)selFrame_);
  std::string interp = "bezier", ease = "none";
  for (const auto& k : trackKeys(ctx.edit.graph(), selTrack_))
    if (int64_t(std::llround(k.frame)) == selFrame_) {
      interp = k.interp;
      ease = k.ease;
    }
  for (const char* i : kInterps) {
    if (ImGui::Selectable(i, interp == i))
      ctx.ok(ctx.edit.setKeyInterpolation(selTrack_, selFrame_, i, ease));
    marks().markLastItem(std::string("menu:interp.") + i);
  }
  ImGui::Separator();
  for (const char* e : kEases) {
    if (ImGui::Selectable((std::string("ease ") + e).c_str(), ease == e))
      ctx.ok(ctx.edit.setKeyInterpolation(selTrack_, selFrame_, interp, e));
    marks().markLastItem(std::string("menu:ease.") + e);
  }
  ImGui::Separator();
  if (ImGui::Selectable("delete key") && ctx.ok(ctx.edit.removeKey(selTrack_, selFrame_)))
    selTrack_.clear();
  marks().markLastItem("menu:key.delete");
  ImGui::EndPopup();
}

void Timeline::draw(EditorContext& ctx) {
  hovered_ = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows);
  const auto& anim = ctx.edit.graph().animation;
  if (!anim) {
    playing_ = false;
    // An undo took the shot away while a key's menu was open: close it, or it keeps the
    // keyboard's shortcuts off.
    if (ImGui::BeginPopup("##keymenu")) {
      ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
    ImGui::TextWrapped(
        "No shot yet. The key button beside a value in the inspector keys it at frame 1 and "
        "starts one (frames 1-48 at 24 fps).");
    return;
  }
  first_ = anim->first;
  last_ = anim->last;
  controls(ctx);
  const float x0 = ImGui::GetCursorScreenPos().x + kLabelWidth;
  const float width = std::max(40.0f, ImGui::GetContentRegionAvail().x - kLabelWidth - 12);
  const ImVec2 top = ImGui::GetCursorScreenPos();
  ruler(ctx, x0, width);
  ImGui::SetCursorScreenPos(ImVec2(top.x, top.y + kRulerHeight + 2));
  const auto tracks = trackNames(ctx.edit.graph());
  for (const auto& t : tracks) trackRow(ctx, t, x0, width);
  if (tracks.empty()) ImGui::TextDisabled("no tracks: key a value in the inspector");
  keyMenu(ctx);
  const float x = xOf(double(ctx.frame), x0, width);
  ImGui::GetWindowDrawList()->AddLine(ImVec2(x, top.y), ImVec2(x, ImGui::GetCursorScreenPos().y),
                                      IM_COL32(90, 170, 255, 255), 2);
  ImGui::Dummy(ImVec2(1, 1));
}

}  // namespace strata::editor
