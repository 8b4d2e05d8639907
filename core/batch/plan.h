#pragma once
// From an item to what renders: its graph with every override applied through GraphEditor (the
// editor's checks and messages, reported at the jobs file's line), and the files it will write.
// GL-free: every item of a jobs file is planned and checked before the first one renders.
#include <string>
#include <vector>

#include "batch/items.h"
#include "graph/graph.h"
#include "graph/registry.h"

namespace strata::batch {

// The item's `set`s and sweep values, its size on every Camera, its turntable angle, and its
// suffix on each Output's file names (`head.exr` → `head_gain-0.5.exr`, below the graph entry's
// folder when it has an explicit name: `head-hq/head_gain-0.5.exr`). Problems go to `diags`
// at the jobs file's line, naming the graph. `applied` gets each change as `target=value`.
// A shot's frame: its tracks applied last (`frame=N` and each track's value recorded), and its
// files numbered after the suffix (anim::framePathWithSuffix: `head_gain-0.5.0001.exr`).
Graph applyItem(const Graph& graph, const Item& item, const Registry& reg, Diagnostics& diags,
                std::vector<std::string>* applied = nullptr);

// `files[i]` are the paths item i writes, resolved and normalized. Two items writing one file,
// or one item writing a file twice, is an error.
void checkCollisions(const std::vector<Item>& items,
                     const std::vector<std::vector<std::string>>& files,
                     const std::string& jobsFile, Diagnostics& diags);

}  // namespace strata::batch
