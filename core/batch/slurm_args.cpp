#include "batch/slurm_args.h"

namespace strata::batch {

std::string arraySpec(const std::vector<int>& indices) {
  std::string s;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    s.append(s.empty() ? "" : ",").append(std::to_string(indices[i]));
    if (j > i) s.append("-").append(std::to_string(indices[j]));
    i = j + 1;
  }
  return s;
}

std::string splitWords(const std::string& text, std::vector<std::string>& words) {
  words.clear();
  std::string w;
  bool inWord = false;
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote)
        quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < text.size())
        w += text[++i];
      else
        w += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      inWord = true;
    } else if (c == '\\' && i + 1 < text.size()) {
      w += text[++i];
      inWord = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (inWord) words.push_back(w);
      w.clear();
      inWord = false;
    } else {
      w += c;
      inWord = true;
    }
  }
  if (quote) return std::string("--sbatch: unterminated ") + quote + " quote";
  if (inWord) words.push_back(w);
  return "";
}

}  // namespace strata::batch
