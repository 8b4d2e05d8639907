// What item names are made of, apart from the parser: values made safe for file names, and
// the sweeps' labels (pure functions of the text).
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "batch/jobs_file.h"

namespace strata::batch {

namespace {

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace

// Letters, digits and . + - as they are; everything else becomes '_'. A long value keeps its
// start and a hash of the whole, so two long values still name two items.
std::string nameSafe(const std::string& s) {
  std::string out;
  for (char c : s)
    out +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' ? c : '_';
  if (out.size() > 40) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%08llx", (unsigned long long)(fnv1a(s) & 0xffffffffULL));
    out = out.substr(0, 24) + "~" + hash;
  }
  return out;
}

void labelSweeps(JobsFile& jobs, Diagnostics& diags) {
  // Item names show each sweep by its label: the shortest tail of its key that no other has.
  auto parts = [](const std::string& key) {
    std::vector<std::string> p{""};
    for (char c : key)
      if (c == '.' || c == '[' || c == ']') {
        if (!p.back().empty()) p.push_back("");
      } else {
        p.back() += c;
      }
    if (p.back().empty()) p.pop_back();
    return p;
  };
  auto tail = [](const std::vector<std::string>& p, size_t k) {
    std::string s;
    for (size_t i = p.size() - std::min(k, p.size()); i < p.size(); ++i)
      s += (s.empty() ? "" : ".") + p[i];
    return s;
  };
  for (auto& s : jobs.sweeps) {
    if (!s.label.empty()) continue;
    const auto mine = parts(s.key);
    for (size_t k = 1; k <= mine.size(); ++k) {
      const bool unique = std::none_of(jobs.sweeps.begin(), jobs.sweeps.end(), [&](const Sweep& o) {
        return &o != &s && tail(parts(o.key), k) == tail(mine, k);
      });
      if (unique || k == mine.size()) {
        s.label = nameSafe(tail(mine, k));
        break;
      }
    }
  }
  for (const auto& s : jobs.sweeps)
    for (const auto& o : jobs.sweeps)
      if (&o != &s && o.label == s.label && &o < &s)
        diags.error(s.loc, "", "two sweeps are labelled '" + s.label + "': give one a 'label:'");
}

}  // namespace strata::batch
