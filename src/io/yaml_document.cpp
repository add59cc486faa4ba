// The text of a scenario before any key is read: size and encoding checks, the document count
// and the nesting, list-length and node-count limits of swan/io/scenario_io.hpp, and the
// bounded read of a file.
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "io/yaml_load_internal.hpp"
#include "swan/io/scenario_io.hpp"

namespace swan::io_internal {
namespace {

/// Index of the first byte that is NUL or breaks UTF-8, or npos.
std::size_t FindBinary(std::string_view text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    if ((c & 0xE0) == 0xC0 && c >= 0xC2) {
      len = 2;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
    } else if ((c & 0xF8) == 0xF0 && c <= 0xF4) {
      len = 4;
    } else {
      return i;
    }
    if (i + len > n) return i;
    for (std::size_t k = 1; k < len; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

YAML::Mark MarkAt(std::string_view text, std::size_t pos) {
  YAML::Mark m;  // 0-based like yaml-cpp's
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++m.line;
      m.column = 0;
    } else {
      ++m.column;
    }
  }
  m.pos = static_cast<int>(std::min<std::size_t>(pos, INT_MAX));
  return m;
}

/// A limit of swan/io/scenario_io.hpp crossed while scanning; thrown out of the event parser.
struct LimitCrossed {
  YAML::Mark mark;
  std::string what;
};

/// Event handler that records where each document starts and enforces the nesting, list-length
/// and node-count limits as the parser streams through the text, before any node is built.
class DocumentScanner : public YAML::EventHandler {
 public:
  explicit DocumentScanner(std::vector<YAML::Mark>& starts) : starts_(starts) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    starts_.push_back(mark);
    open_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { Node(mark); }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(mark, true);
  }
  void OnSequenceEnd() override { open_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(mark, false);
  }
  void OnMapEnd() override { open_.pop_back(); }

 private:
  struct Open_ {
    bool sequence;
    std::size_t elements;
  };
  void Node(const YAML::Mark& mark) {
    if (!open_.empty()) {
      Open_& parent = open_.back();
      ++parent.elements;
      if (parent.sequence && parent.elements > kMaxScenarioListLength) {
        throw LimitCrossed{mark, "a list longer than " + std::to_string(kMaxScenarioListLength) +
                                     " elements (the limit of one sequence)"};
      }
      if (!parent.sequence && parent.elements > 2 * kMaxScenarioMappingKeys) {  // a key and a value each
        throw LimitCrossed{mark, "a mapping with more than " + std::to_string(kMaxScenarioMappingKeys) +
                                     " keys (the limit of one block; the schema's blocks have a few dozen at most)"};
      }
    }
    if (++nodes_ > kMaxScenarioNodes) {
      throw LimitCrossed{mark, "more than " + std::to_string(kMaxScenarioNodes) +
                                   " values in the file (the limit of scalars, lists and mappings)"};
    }
  }
  void Open(const YAML::Mark& mark, bool sequence) {
    Node(mark);
    if (open_.size() >= static_cast<std::size_t>(kMaxScenarioNesting)) {
      throw LimitCrossed{mark, "nesting deeper than " + std::to_string(kMaxScenarioNesting) +
                                   " levels of lists and mappings (a scenario needs at most 5)"};
    }
    open_.push_back({sequence, 0});
  }

  std::vector<YAML::Mark>& starts_;
  std::vector<Open_> open_;
  std::size_t nodes_{0};
};

std::string TooLargeText(std::size_t bytes_seen, bool at_least) {
  return std::string("file is ") + (at_least ? "larger than " : "") + std::to_string(bytes_seen) +
         " bytes; a scenario file is at most " + std::to_string(kMaxScenarioBytes) + " bytes (4 MiB)";
}

}  // namespace

bool ParseDocument(std::string_view text, LoadContext& ctx, YAML::Node& root) {
  if (text.size() > kMaxScenarioBytes) {
    ctx.Add("", "", TooLargeText(text.size(), false), YAML::Mark::null_mark(), false);
    return false;
  }
  if (const std::size_t bad = FindBinary(text); bad != std::string_view::npos) {
    ctx.Add("", "", "not a text file: byte " + std::to_string(bad) + " is not UTF-8 text (binary data?)",
            MarkAt(text, bad), false);
    return false;
  }
  // Count the documents with the event parser first. YAML::LoadAll is not used: yaml-cpp 0.7
  // loops forever (allocating) on a document that starts with a stray ',' because the parser
  // returns a document without consuming the token; here a document that starts where the
  // previous one did is reported as a syntax error instead.
  std::vector<YAML::Mark> starts;
  try {
    std::istringstream stream{std::string(text)};
    YAML::Parser parser(stream);
    DocumentScanner scanner(starts);
    while (starts.size() < 3 && parser.HandleNextDocument(scanner)) {
      if (starts.size() >= 2 && starts[starts.size() - 1].pos == starts[starts.size() - 2].pos) {
        ctx.Add("", "", "YAML syntax error: unexpected character", starts.back(), false);
        return false;
      }
    }
    if (starts.size() == 1) root = YAML::Load(std::string(text));
  } catch (const LimitCrossed& e) {
    ctx.Add("", "", e.what, e.mark, false);
    return false;
  } catch (const YAML::Exception& e) {
    ctx.Add("", "", "YAML syntax error: " + e.msg, e.mark, false);
    return false;
  }
  if (starts.empty()) {
    ctx.Add("", "", "file is empty; expected a mapping", YAML::Mark::null_mark(), false);
    return false;
  }
  if (starts.size() > 1) {
    ctx.Add("", "", "only one YAML document is allowed", starts[1], false);
    return false;
  }
  if (root.IsNull()) {
    ctx.Add("", "", "file is empty; expected a mapping", root.Mark(), false);
    return false;
  }
  if (!root.IsMap()) {
    ctx.Add("", RenderNode(root), "the top level must be a mapping (key: value lines)", root.Mark(), false);
    return false;
  }
  return true;
}

std::string ReadTextFile(const std::string& path) {
  auto fail = [&](const std::string& why) -> std::string {
    Violation v;
    v.allowed = why;
    throw ConfigError(path, {v});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail("is a directory; expected a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::string("cannot open the file: ") + std::strerror(errno));
  // At most one byte past the limit is read, so /dev/zero or a huge file costs 4 MiB, not more.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) return fail(std::string("cannot read the file: ") + std::strerror(errno));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes) return fail(TooLargeText(kMaxScenarioBytes, true));
  return text;
}

}  // namespace swan::io_internal
