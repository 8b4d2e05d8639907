#include "batch/plan.h"

#include <charconv>
#include <filesystem>
#include <map>

#include "anim/animation.h"
#include "graph/graph_animation.h"
#include "graph/graph_editor.h"
#include "graph/param_view.h"

namespace strata::batch {

namespace {

std::string numberText(double d) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

}  // namespace

Graph applyItem(const Graph& graph, const Item& item, const Registry& reg, Diagnostics& diags,
                std::vector<std::string>* applied) {
  const std::string where = std::filesystem::path(graph.file).filename().string();
  GraphEditor ed(graph, reg);
  auto record = [&](const std::string& target, const std::string& value) {
    if (applied) applied->push_back(target + "=" + value);
  };
  for (const auto& s : item.sets) {
    if (auto e = ed.setByName(s.target, s.value.yaml); !e.empty())
      diags.error(s.loc, "", "'" + s.target + "' in " + where + ": " + e);
    else
      record(s.target, s.value.yaml);
  }
  int w = 0, h = 0;
  if (!item.size.empty() && parseSize(item.size, w, h)) {
    for (const auto& n : graph.nodes)
      if (n.type == "Camera") {
        for (const auto& [param, v] : {std::pair{"width", w}, std::pair{"height", h}})
          if (auto e = ed.setParam(n.id, param, std::to_string(v)); !e.empty())
            diags.error(item.sizeLoc, "", "size in " + where + ": " + e);
      }
    record("size", item.size);
  }
  if (item.view >= 0) {
    std::vector<std::string> cameras;
    for (const auto& n : ed.graph().nodes)
      if (n.type == "Camera") cameras.push_back(n.id);
    std::string cam = item.camera;
    if (cam.empty() && cameras.size() == 1) cam = cameras[0];
    const NodeSpec* node = cam.empty() ? nullptr : ed.graph().find(cam);
    if (cam.empty()) {
      std::string list;
      for (const auto& c : cameras) list += (list.empty() ? "" : ", ") + c;
      diags.error(item.turntableLoc, "",
                  "turntable in " + where + ": " +
                      (cameras.empty() ? std::string("the graph has no Camera")
                                       : "the graph has " + std::to_string(cameras.size()) +
                                             " cameras (" + list + "): name one with 'camera:'"));
    } else if (!node || node->type != "Camera") {
      diags.error(
          item.turntableLoc, "",
          "turntable in " + where + ": '" + cam + "' is not a Camera" + suggestion(cam, cameras));
    } else {
      // The turntable starts where the graph's camera looks from, so a view tuned in the editor
      // is the first frame.
      const ParamView p(reg.find("Camera")->params, node->params);
      const double az = p.number("azimuth") + item.view * item.degrees / item.views;
      const std::string text = numberText(az);
      if (auto e = ed.setParam(cam, "azimuth", text); !e.empty())
        diags.error(item.turntableLoc, "", "turntable in " + where + ": " + e);
      record(cam + ".azimuth", text);
    }
  }
  Graph g = ed.graph();
  if (item.shot) {
    // The shot's tracks at the item's frame, over the sets and sweeps (a track wins).
    std::vector<std::pair<std::string, std::string>> values;
    if (const std::string e = applyAnimationFrame(g, reg, item.frame, &values); !e.empty())
      diags.error(item.shotLoc, "", "shot in " + where + ": " + e);
    record("frame", std::to_string(item.frame));
    for (const auto& [target, value] : values) record(target, value);
  }
  if (item.suffix.empty() && item.folder.empty() && !item.shot) return g;
  for (auto& n : g.nodes) {
    const NodeDecl* d = reg.find(n.type);
    if (!d || d->category != NodeCategory::Output) continue;
    for (auto& p : n.params) {
      const ParamDecl* pd = d->param(p.name);
      if (!pd || pd->type != ParamType::Path || !std::holds_alternative<std::string>(p.value))
        continue;
      std::filesystem::path f(std::get<std::string>(p.value));
      if (item.shot)  // head_kd-0.7.0001.exr, also from head.####.exr
        f = anim::framePathWithSuffix(f.string(), item.suffix, item.frame);
      else
        f.replace_filename(f.stem().string() + item.suffix + f.extension().string());
      if (!item.folder.empty() && f.is_relative()) f = std::filesystem::path(item.folder) / f;
      p.value = f.string();
    }
  }
  return g;
}

void checkCollisions(const std::vector<Item>& items,
                     const std::vector<std::vector<std::string>>& files,
                     const std::string& jobsFile, Diagnostics& diags) {
  std::map<std::string, size_t> owner;
  for (size_t i = 0; i < items.size() && i < files.size(); ++i)
    for (const auto& f : files[i]) {
      auto [it, fresh] = owner.emplace(f, i);
      if (fresh) continue;
      if (it->second == i)
        diags.error(
            {jobsFile, 0, 0}, "",
            "item '" + items[i].name + "' writes " + f + " twice (two Output nodes name one file)");
      else
        diags.error({jobsFile, 0, 0}, "",
                    "items '" + items[it->second].name + "' and '" + items[i].name +
                        "' both write " + f +
                        ": every item needs its own files (give one graph entry a 'name:', and its "
                        "files go to a folder of that name)");
    }
}

}  // namespace strata::batch
