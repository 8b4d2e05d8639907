#include "batch/manifest.h"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "base/error.h"

namespace strata::batch {

namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

std::string number(double d) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::fixed, 3);
  return std::string(buf, r.ptr);
}

// A JSON object written key by key; optional keys are left out when empty.
class Object {
 public:
  Object& raw(const std::string& key, const std::string& json) {
    if (text_.size() > 1) text_ += ',';
    text_ += quote(key);
    text_ += ':';
    text_ += json;
    return *this;
  }
  Object& str(const std::string& key, const std::string& v) { return raw(key, quote(v)); }
  Object& maybe(const std::string& key, const std::string& v) {
    return v.empty() ? *this : str(key, v);
  }
  Object& num(const std::string& key, int64_t v) { return raw(key, std::to_string(v)); }
  std::string done() const { return text_ + "}"; }

 private:
  std::string text_ = "{";
};

template <typename T, typename F>
std::string array(const std::vector<T>& items, F&& each) {
  std::string s = "[";
  for (const auto& x : items) {
    if (s.size() > 1) s += ',';
    s += each(x);
  }
  return s + "]";
}

template <typename Pairs, typename F>
std::string map(const Pairs& pairs, F&& value) {
  std::string s = "{";
  for (const auto& [k, v] : pairs) {
    if (s.size() > 1) s += ',';
    s += quote(k);
    s += ':';
    s += value(v);
  }
  return s + "}";
}

template <typename T>
T get(const YAML::Node& n, const char* key, T fallback) {
  const YAML::Node v = n[key];
  return v && v.IsScalar() ? v.as<T>() : fallback;
}

}  // namespace

std::string toJsonLine(const Entry& e) {
  Object o;
  o.str("event", e.event).str("item", e.item).num("index", int64_t(e.index)).str("shard", e.shard);
  o.str("host", e.host).num("pid", e.pid).maybe("slurm", e.slurm).str("time", e.time);
  o.maybe("key", e.key);
  if (e.event != "started") {
    o.maybe("build", e.build).maybe("graph", e.graph).maybe("graph_hash", e.graphHash);
    o.raw("inputs", map(e.inputs, quote));
    o.raw("overrides", array(e.overrides, quote));
    o.num("seed", e.seed).num("passes", e.passes).maybe("size", e.size);
    o.raw("samples", map(e.samples, [](int64_t v) { return std::to_string(v); }));
    o.raw("nodes", array(e.nodes, [](const NodeRecord& n) {
            return Object()
                .str("id", n.id)
                .str("type", n.type)
                .raw("executed", n.executed ? "true" : "false")
                .raw("gpu_ms", number(n.gpuMs))
                .raw("cpu_ms", number(n.cpuMs))
                .done();
          }));
    o.raw("outputs", array(e.outputs, [](const OutputRecord& f) {
            return Object()
                .str("path", f.path)
                .num("bytes", int64_t(f.bytes))
                .num("mtime", f.mtime)
                .done();
          }));
    o.raw("ms", number(e.ms)).maybe("error", e.error);
  }
  return o.done();
}

bool parseJsonLine(const std::string& line, Entry& e) {
  if (line.empty() || line.front() != '{' || line.back() != '}') return false;
  try {
    const YAML::Node n = YAML::Load(line);
    if (!n.IsMap() || !n["event"] || !n["item"]) return false;
    e = Entry{};
    e.event = get<std::string>(n, "event", "");
    e.item = get<std::string>(n, "item", "");
    e.index = get<size_t>(n, "index", 0);
    e.shard = get<std::string>(n, "shard", "");
    e.host = get<std::string>(n, "host", "");
    e.pid = get<int64_t>(n, "pid", 0);
    e.slurm = get<std::string>(n, "slurm", "");
    e.time = get<std::string>(n, "time", "");
    e.key = get<std::string>(n, "key", "");
    e.build = get<std::string>(n, "build", "");
    e.graph = get<std::string>(n, "graph", "");
    e.graphHash = get<std::string>(n, "graph_hash", "");
    if (auto in = n["inputs"]; in && in.IsMap())
      for (const auto& kv : in)
        e.inputs.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    if (auto ov = n["overrides"]; ov && ov.IsSequence())
      for (const auto& x : ov) e.overrides.push_back(x.as<std::string>());
    e.seed = get<uint32_t>(n, "seed", 0);
    // A manifest written before shots says `frames`: its batch resumes all the same.
    e.passes = get<int>(n, "passes", get<int>(n, "frames", 0));
    e.size = get<std::string>(n, "size", "");
    if (auto s = n["samples"]; s && s.IsMap())
      for (const auto& kv : s) e.samples[kv.first.as<std::string>()] = kv.second.as<int64_t>();
    if (auto ns = n["nodes"]; ns && ns.IsSequence())
      for (const auto& x : ns)
        e.nodes.push_back({get<std::string>(x, "id", ""), get<std::string>(x, "type", ""),
                           get<bool>(x, "executed", false), get<double>(x, "gpu_ms", 0),
                           get<double>(x, "cpu_ms", 0)});
    if (auto os = n["outputs"]; os && os.IsSequence())
      for (const auto& x : os)
        e.outputs.push_back({get<std::string>(x, "path", ""), get<uint64_t>(x, "bytes", 0),
                             get<int64_t>(x, "mtime", 0)});
    e.ms = get<double>(n, "ms", 0);
    e.error = get<std::string>(n, "error", "");
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string manifestPath(const std::string& batchDir, int shard, int shards) {
  return (std::filesystem::path(batchDir) /
          ("manifest." + std::to_string(shard) + "-of-" + std::to_string(shards) + ".jsonl"))
      .string();
}

std::vector<Entry> readManifests(const std::string& batchDir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(batchDir, ec)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("manifest.", 0) == 0 && f.path().extension() == ".jsonl")
      files.push_back(f.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Entry> entries;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::string line;
    while (std::getline(in, line)) {
      Entry e;
      if (parseJsonLine(line, e)) entries.push_back(std::move(e));
    }
  }
  return entries;
}

ManifestWriter::ManifestWriter(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path + ": cannot open the manifest: " + std::strerror(errno));
  // A line torn by a crash of the host must not swallow the first line appended after it.
  char last = '\n';
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size > 0 && ::pread(fd_, &last, 1, size - 1) == 1 && last != '\n' &&
      ::write(fd_, "\n", 1) != 1)
    throw Error(path + ": cannot append to the manifest: " + std::strerror(errno));
}

ManifestWriter::~ManifestWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void ManifestWriter::append(const Entry& e) {
  const std::string line = toJsonLine(e) + "\n";
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != ssize_t(line.size()))
    throw Error(path_ + ": cannot append to the manifest: " +
                (n < 0 ? std::strerror(errno) : std::string("short write")));
  // A task killed right after an item must not lose the line that says it was done.
  ::fsync(fd_);
}

std::string manifestTime() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace strata::batch
