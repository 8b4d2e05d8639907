#pragma once
// The one declaration of a node type: its parameters, inputs and outputs. YAML validation,
// saving (which values are defaults), the CLI's docs and the editor all read this, so adding
// a node type never touches them.
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "graph/value.h"

namespace strata {

class Diagnostics;
class NodeImpl;
class ParamView;
struct NodeSpec;

// What flows along a link. Image-like types are 2D float textures of the camera's size.
enum class PortType {
  Volume,
  Transfer,
  Environment,
  Camera,
  Surfaces,
  Hit,       // FirstHit's G-buffer bundle: position, normal, depth, mask + the scene it came from
  Color,     // RGBA image: RGB radiance, A coverage
  Scalar,    // grey image stored as RGB = value, A coverage
  Depth,     // camera-space Z in R
  Normal,    // world-space unit normal in RGB
  Position,  // world-space position in RGB
  // light arriving through the volume on a coarse grid (the LightCache node)
  LightCache,
  Cut,  // a cut-away shape (CutPlane, CutSphere, CutBox) for a Cutaway to apply
};
const char* toString(PortType t);
bool isImageType(PortType t);

struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Float;
  Value def;  // std::monostate = no default (optional parameter that is absent)
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // Enum
  int tupleSize = 0;                 // TupleList
  bool required = false;
  // The range a slider spans when the valid range is wider than anyone drags (a gain is valid
  // up to 1e6 but lives in [0, 4]); typed values may still go to min/max. NaN: min/max.
  double uiMin = std::numeric_limits<double>::quiet_NaN();
  double uiMax = std::numeric_limits<double>::quiet_NaN();
  bool folders = false;  // Path: a folder is a value too (a DICOM series); the picker offers it
};

struct InputDecl {
  std::string name;
  std::vector<PortType> accepts;
  std::string doc;
  bool required = true;
  bool multi = false;                 // a list of links, each with its own attributes
  std::vector<ParamDecl> linkParams;  // per-link attributes of a multi input (gain, mode, ...)
  bool accepts_(PortType t) const;
};

// What a stochastic pass's running estimate of one output does when only the camera moves
// (the scene, the pass's parameters and the image size unchanged). Declared per output because
// one pass can write both kinds (IsoBeauty: diffuse does not depend on the view, specular does).
enum class ViewReuse {
  Reset,      // start the estimate over (the default: nothing is assumed about the output)
  Reproject,  // a function of the surface point alone (diffuse, AO): the history is carried to
              // the new view through the hit positions, with disocclusion tests
  Bounded,    // changes with the view direction (specular): carried like Reproject, but with at
              // most NodeDecl::historyParam frames of it kept across each move (0: a reset)
};
const char* toString(ViewReuse r);

struct OutputDecl {
  std::string name;
  PortType type;
  std::string doc;
  ViewReuse reuse = ViewReuse::Reset;
};

enum class NodeCategory { Resource, Pass, Output };

struct NodeDecl {
  std::string type;
  NodeCategory category = NodeCategory::Pass;
  std::string doc;
  std::vector<ParamDecl> params;
  std::vector<InputDecl> inputs;
  std::vector<OutputDecl> outputs;  // the first one is what a bare `node` link means
  // Checks that need more than one parameter (list lengths agree, ...). Optional.
  std::function<void(const NodeSpec&, const ParamView&, Diagnostics&)> check;
  // Checks against the nodes upstream (a pass that needs two surfaces). `upstream(node, input)`
  // gives the node an input links to, or null. Optional; runs once the links are resolved.
  using Upstream = std::function<const NodeSpec*(const NodeSpec&, const std::string&)>;
  std::function<void(const NodeSpec&, const ParamView&, const Upstream&, Diagnostics&)> checkLinks;
  // Checks of the files a resource reads, short of GL (headers, data sizes, complete streams):
  // `strata validate` runs them with `dir` the graph's folder; rendering runs the same reader.
  // Optional.
  std::function<void(const NodeSpec&, const ParamView&, const std::string& dir, Diagnostics&)>
      checkFiles;
  std::function<std::unique_ptr<NodeImpl>()> create;
  // Uses random numbers: its cache key includes the seed and the frame.
  bool stochastic = false;
  // The integer parameters that set how many random samples it takes per pixel and frame:
  // what `strata bench --tradeoff` sweeps.
  std::vector<std::string> sampleParams;
  // What the result depends on, read by the executor (which never looks at the type):
  // `viewParams` are the parameters that only move the view (a camera's pose, not its size);
  // an edit of nothing but these upstream of a stochastic pass is a camera move, and the pass's
  // outputs then keep their history as each OutputDecl::reuse says. `historyParam` names the
  // integer parameter that bounds what a ViewReuse::Bounded output keeps.
  std::vector<std::string> viewParams;
  std::string historyParam;

  const ParamDecl* param(const std::string& name) const;
  const InputDecl* input(const std::string& name) const;
  const OutputDecl* output(const std::string& name) const;
  int outputIndex(const std::string& name) const;
};

}  // namespace strata
