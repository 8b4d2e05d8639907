// The README and docs/ as a reader follows them: every relative link and #anchor resolves to a
// file and a heading that exist (by GitHub's heading-to-anchor rule), and every
// `strata SUBCOMMAND --flag` the docs show names a subcommand that exists and flags its --help
// lists. A page renamed, a heading reworded or a flag renamed turns this red, without a network.
// GCC 12 at -O1 (the sanitizer build) warns falsely that <regex>'s std::function members may
// be used uninitialized; the pragma must come before the first header that brings them in.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace strata;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

// A line opening or closing a fenced code block: ``` or ~~~ after up to three spaces.
std::string fenceOf(const std::string& line) {
  const size_t i = line.find_first_not_of(' ');
  if (i == std::string::npos || i > 3) return "";
  if (line.compare(i, 3, "```") == 0) return "```";
  if (line.compare(i, 3, "~~~") == 0) return "~~~";
  return "";
}

struct Page {
  std::vector<std::string> prose;                    // lines outside code fences ("" inside)
  std::vector<std::vector<std::string>> codeBlocks;  // each fenced block's lines
};

Page splitPage(const std::string& text) {
  Page p;
  std::string fence;
  for (const std::string& l : linesOf(text)) {
    const std::string f = fenceOf(l);
    if (!fence.empty()) {
      if (f == fence)
        fence.clear();
      else
        p.codeBlocks.back().push_back(l);
      p.prose.push_back("");
    } else if (!f.empty()) {
      fence = f;
      p.codeBlocks.emplace_back();
      p.prose.push_back("");
    } else {
      p.prose.push_back(l);
    }
  }
  return p;
}

// Decodes one UTF-8 code point at s[i], advancing i (a stray byte counts as itself).
uint32_t nextCodePoint(const std::string& s, size_t& i) {
  const auto b = static_cast<unsigned char>(s[i++]);
  int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : b >= 0xC0 ? 1 : 0;
  uint32_t cp = extra == 3 ? b & 0x07 : extra == 2 ? b & 0x0F : extra == 1 ? b & 0x1F : b;
  for (; extra > 0 && i < s.size(); --extra)
    cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  return cp;
}

// Letters and digits beyond ASCII as GitHub keeps them in anchors: Latin, Greek, Cyrillic and
// the rest, but not the punctuation, arrows, dashes and signs (×, ², →, –) these docs use.
bool keptNonAscii(uint32_t cp) {
  if (cp < 0xC0 || cp == 0xD7 || cp == 0xF7) return false;
  if (cp >= 0x2000 && cp <= 0x2BFF) return false;  // punctuation, super/subscripts, arrows, maths
  if (cp >= 0x3000 && cp <= 0x303F) return false;
  return true;
}

// GitHub's rule: the heading's text (a link's text for a link, code spans' text kept, HTML
// tags dropped) lowercased, every character but letters, digits, spaces, hyphens and
// underscores removed, spaces turned into hyphens. Repeats get -1, -2 in anchorsOf.
std::string githubSlug(std::string heading) {
  heading = std::regex_replace(heading, std::regex(R"(!?\[([^\]]*)\]\([^)]*\))"), "$1");
  heading = std::regex_replace(heading, std::regex("<[^>]+>"), "");
  std::string out;
  for (size_t i = 0; i < heading.size();) {
    const uint32_t cp = nextCodePoint(heading, i);
    if (cp < 0x80) {
      const char c = char(cp);
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')
        out += char(std::tolower(static_cast<unsigned char>(c)));
      else if (c == ' ')
        out += '-';
    } else if (keptNonAscii(cp)) {
      size_t start = i - 1;
      while (start > 0 && (static_cast<unsigned char>(heading[start]) & 0xC0) == 0x80) --start;
      out += heading.substr(start, i - start);
    }
  }
  return out;
}

std::set<std::string> anchorsOf(const std::string& text) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  static const std::regex heading(R"(^ {0,3}#{1,6}[ \t]+(.*?)[ \t]*#*[ \t]*$)");
  for (const std::string& l : splitPage(text).prose) {
    std::smatch m;
    if (!std::regex_match(l, m, heading)) continue;
    const std::string s = githubSlug(m[1].str());
    const int n = seen[s]++;
    out.insert(n == 0 ? s : s + "-" + std::to_string(n));
  }
  return out;
}

// Every broken relative link of `files` (paths inside `root`), as "file:line: target: why".
std::vector<std::string> brokenLinks(const fs::path& root, const std::vector<fs::path>& files) {
  std::vector<std::string> out;
  static const std::regex link(
      R"(!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\))");
  static const std::regex html(R"re(<(?:img|a)\b[^>]*?\b(?:src|href)="([^"]+)")re",
                               std::regex::icase);
  static const std::regex codeSpan("`[^`]*`");
  static const std::regex scheme("^[a-zA-Z][a-zA-Z0-9+.-]*:");
  const fs::path canonicalRoot = fs::weakly_canonical(root);
  for (const fs::path& file : files) {
    const auto prose = splitPage(readFile(file)).prose;
    for (size_t n = 0; n < prose.size(); ++n) {
      const std::string line = std::regex_replace(prose[n], codeSpan, "");
      std::vector<std::string> targets;
      for (auto it = std::sregex_iterator(line.begin(), line.end(), link);
           it != std::sregex_iterator(); ++it)
        targets.push_back((*it)[1].str());
      for (auto it = std::sregex_iterator(line.begin(), line.end(), html);
           it != std::sregex_iterator(); ++it)
        targets.push_back((*it)[1].str());
      for (const std::string& target : targets) {
        if (std::regex_search(target, scheme)) continue;  // http:, mailto:
        const std::string where =
            fs::relative(file, root).string() + ":" + std::to_string(n + 1) + ": " + target + ": ";
        const size_t hash = target.find('#');
        const std::string path = target.substr(0, hash);
        const std::string anchor = hash == std::string::npos ? "" : target.substr(hash + 1);
        const fs::path dest = path.empty() ? file : fs::weakly_canonical(file.parent_path() / path);
        const std::string rel = fs::relative(dest, canonicalRoot).string();
        if (rel.rfind("..", 0) == 0) {
          out.push_back(where + "leaves the repository");
        } else if (!fs::exists(dest)) {
          out.push_back(where + "no such file " + rel);
        } else if (!anchor.empty()) {
          if (dest.extension() != ".md")
            out.push_back(where + "an anchor into a file that is not Markdown");
          else if (!anchorsOf(readFile(dest)).count(anchor))
            out.push_back(where + "no heading with anchor #" + anchor + " in " + rel);
        }
      }
    }
  }
  return out;
}

const fs::path kRoot = STRATA_SOURCE_DIR;

std::vector<fs::path> docFiles(const fs::path& root) {
  std::vector<fs::path> out{root / "README.md"};
  if (fs::is_directory(root / "docs"))
    for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
      if (e.path().extension() == ".md") out.push_back(e.path());
  std::sort(out.begin() + 1, out.end());
  return out;
}

// One `strata ...` command as the docs show it: its subcommand and the flags it uses.
struct ShownCommand {
  std::string where, subcommand;
  std::vector<std::string> flags;
};

// The command's words up to where the shell would end it (a pipe, a redirection, a comment,
// `&&` or `;`), from "strata" or a path ending in "/strata".
std::optional<ShownCommand> parseCommand(const std::string& text, const std::string& where) {
  static const std::regex start(R"((^|[\s(`])(?:\S*/)?strata\s+([a-z][a-z-]*)\b(.*))");
  std::smatch m;
  if (!std::regex_search(text, m, start)) return std::nullopt;
  ShownCommand c{where, m[2].str(), {}};
  std::stringstream rest(m[3].str());
  for (std::string w; rest >> w;) {
    if (w == "|" || w == "&&" || w == ";" || w == "||" || w[0] == '>' || w[0] == '#') break;
    static const std::regex flag(R"(^[\[(]*(--?[a-zA-Z][a-zA-Z0-9-]*))");
    std::smatch f;
    if (std::regex_search(w, f, flag)) c.flags.push_back(f[1].str());
  }
  return c;
}

std::vector<ShownCommand> shownCommands(const std::vector<fs::path>& files) {
  std::vector<ShownCommand> out;
  static const std::regex codeSpan("`([^`]*)`");
  for (const fs::path& file : files) {
    const std::string text = readFile(file);
    const Page page = splitPage(text);
    const std::string name = fs::relative(file, kRoot).string();
    for (const auto& block : page.codeBlocks) {
      // A backslash at the end of a line continues the command.
      std::string joined;
      for (const std::string& l : block) {
        if (!l.empty() && l.back() == '\\') {
          joined += l.substr(0, l.size() - 1) + " ";
          continue;
        }
        if (auto c = parseCommand(joined + l, name + " (code block)")) out.push_back(*c);
        joined.clear();
      }
    }
    for (size_t n = 0; n < page.prose.size(); ++n)
      for (auto it = std::sregex_iterator(page.prose[n].begin(), page.prose[n].end(), codeSpan);
           it != std::sregex_iterator(); ++it) {
        const std::string span = (*it)[1].str();
        if (span.rfind("strata ", 0) != 0 && span.find("/strata ") == std::string::npos) continue;
        if (auto c = parseCommand(span, name + ":" + std::to_string(n + 1))) out.push_back(*c);
      }
  }
  return out;
}

std::set<std::string> flagsIn(const std::string& help) {
  std::set<std::string> out{"-h", "--help"};
  static const std::regex flag(R"((^|[\s,])(--?[a-zA-Z][a-zA-Z0-9-]*))");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), flag); it != std::sregex_iterator();
       ++it)
    out.insert((*it)[2].str());
  return out;
}

}  // namespace

TEST(DocsLinks, HeadingsBecomeGithubAnchors) {
  // Examples worked by hand from GitHub's rule, one per thing it drops or keeps.
  EXPECT_EQ(githubSlug("Golden tests in a user's CI: `strata test`"),
            "golden-tests-in-a-users-ci-strata-test");
  EXPECT_EQ(githubSlug("Speed: the paper's Table 1 on this machine"),
            "speed-the-papers-table-1-on-this-machine");
  EXPECT_EQ(githubSlug("Scatter at a tenth of its cost"), "scatter-at-a-tenth-of-its-cost");
  EXPECT_EQ(githubSlug("Resume, manifests and logs"), "resume-manifests-and-logs");
  EXPECT_EQ(githubSlug("AO × 4 → 512² (a_b)"), "ao--4--512-a_b");
  EXPECT_EQ(githubSlug("Größe [link](x.md)"), "größe-link");
  const auto a = anchorsOf("# Top\n```\n# not a heading\n```\n## Notes\n### Notes\n");
  EXPECT_EQ(a, (std::set<std::string>{"top", "notes", "notes-1"}));
}

TEST(DocsLinks, ABrokenLinkOrAnchorIsReportedWithItsLine) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "docs");
  test::writeText(dir.file("README.md"),
                  "# Top\n\n## Good part\n\n[ok](#good-part) [page](docs/a.md#a-heading)\n"
                  "[gone](docs/missing.md) ![pic](docs/none.png) [typo](#good-parts)\n"
                  "`[in code](nowhere.md)` [web](https://example.com/x)\n");
  test::writeText(dir.file("docs/a.md"),
                  "# A heading\n\n[back](../README.md#top) [bad](../README.md#bottom)\n"
                  "[out](../../elsewhere.md)\n```\n[fenced](nowhere.md)\n```\n");
  const auto broken = brokenLinks(dir.path(), {dir.path() / "README.md", dir.path() / "docs/a.md"});
  const std::vector<std::string> want = {
      "README.md:6: docs/missing.md: no such file docs/missing.md",
      "README.md:6: docs/none.png: no such file docs/none.png",
      "README.md:6: #good-parts: no heading with anchor #good-parts in README.md",
      "docs/a.md:3: ../README.md#bottom: no heading with anchor #bottom in README.md",
      "docs/a.md:4: ../../elsewhere.md: leaves the repository"};
  EXPECT_EQ(broken, want);
}

TEST(DocsLinks, EveryRelativeLinkAndAnchorResolves) {
  const auto files = docFiles(kRoot);
  ASSERT_GE(files.size(), 5u) << "README.md and docs/ should be there";
  const auto broken = brokenLinks(kRoot, files);
  std::string all;
  for (const auto& b : broken) all += b + "\n";
  EXPECT_TRUE(broken.empty()) << all;
}

TEST(DocsLinks, CommandsShownNameRealSubcommandsAndFlags) {
  const auto commands = shownCommands(docFiles(kRoot));
  // The docs show dozens of commands; finding few means the parser lost them.
  ASSERT_GE(commands.size(), 30u);
  std::string top;
  ASSERT_EQ(test::runStrata("--help", &top), 0) << top;
  std::map<std::string, std::set<std::string>> flags;  // per subcommand its --help's flags
  std::string wrong;
  int checked = 0, skipped = 0;
  for (const auto& c : commands) {
    if (!std::regex_search(top, std::regex("\n  " + c.subcommand + " "))) {
#ifndef STRATA_TEST_HAVE_EDITOR
      if (c.subcommand == "edit") {
        ++skipped;  // this build has no editor (STRATA_WITH_EDITOR=OFF)
        continue;
      }
#endif
      wrong += c.where + ": `strata " + c.subcommand + "` is no subcommand\n";
      continue;
    }
    if (!flags.count(c.subcommand)) {
      std::string help;
      EXPECT_EQ(test::runStrata(c.subcommand + " --help", &help), 0) << help;
      flags[c.subcommand] = flagsIn(help);
    }
    for (const auto& f : c.flags) {
      ++checked;
      if (!flags[c.subcommand].count(f))
        wrong +=
            c.where + ": `strata " + c.subcommand + " " + f + "`: " + f + " is not in its --help\n";
    }
  }
  std::printf("%zu commands shown, %d flags checked, %d edit commands skipped (no editor)\n",
              commands.size(), checked, skipped);
  EXPECT_TRUE(wrong.empty()) << wrong;
}

TEST(DocsLinks, AFlagThatNoSubcommandHasIsCaught) {
  // The same check on a planted page: a made-up flag and a made-up subcommand.
  test::TempDir dir;
  test::writeText(dir.file("x.md"),
                  "Run `strata render a.yaml --no-such-flag`.\n```sh\nstrata frobnicate x\n"
                  "./build/app/strata render g.yaml \\\n  --size 8x8 --profile | tee log\n```\n");
  const auto commands = shownCommands({dir.path() / "x.md"});
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[0].subcommand, "frobnicate");
  EXPECT_EQ(commands[1].subcommand, "render");
  EXPECT_EQ(commands[1].flags, (std::vector<std::string>{"--size", "--profile"}));
  EXPECT_EQ(commands[2].flags, (std::vector<std::string>{"--no-such-flag"}));
  std::string help;
  ASSERT_EQ(test::runStrata("render --help", &help), 0);
  const auto known = flagsIn(help);
  EXPECT_TRUE(known.count("--size") && known.count("--profile") && known.count("-o"));
  EXPECT_FALSE(known.count("--no-such-flag"));
}
