// Checks on a URDF's text before an XML parser reads it (docs/fuzzing.md): urdfdom parses
// with TinyXML 2.6, which reads past the end of its buffer on truncated UTF-8 sequences,
// recurses once per nested element, and whose tree urdfdom leaks when the joints form a
// loop. So the text must be UTF-8 without control characters, nested no deeper than
// kMaxXmlDepth, and the joint graph (read by TinyXML itself, as urdfdom reads it) a tree.
#include "urdf_precheck.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

namespace ppfc::kinematics::detail {
namespace {

std::string at_line(std::string_view x, std::size_t offset, const std::string& what) {
  const auto line =
      1 + std::count(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
  return "line " + std::to_string(line) + ": " + what;
}

std::string hex(unsigned char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02X", static_cast<unsigned>(c));
  return buffer;
}

// The length of the UTF-8 sequence at x[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), or 0 if the bytes there are not one.
std::size_t utf8_sequence_length(std::string_view x, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(x[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) low = 0xA0;
    if (c == 0xED) high = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) low = 0x90;
    if (c == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + n > x.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

// TinyXML's first character of a name: a letter, '_', or any byte of a multi-byte
// UTF-8 character.
bool starts_name(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
         static_cast<unsigned char>(c) >= 0x80;
}

// The end of the start tag whose '<' is at x[i]: the index of its '>' (x.size() if it has
// none), read as TinyXML reads attributes (a value is quoted by ' or ", or runs to white
// space, '/' or '>'); `empty` tells <a/>.
std::size_t end_of_start_tag(std::string_view x, std::size_t i, bool& empty) {
  std::size_t j = i + 1;
  while (j < x.size() && !is_space(x[j]) && x[j] != '/' && x[j] != '>') ++j;  // the name
  empty = false;
  while (j < x.size()) {
    while (j < x.size() && is_space(x[j])) ++j;
    if (j >= x.size()) break;
    if (x[j] == '>') return j;
    if (x[j] == '/') {
      if (j + 1 < x.size() && x[j + 1] == '>') {
        empty = true;
        return j + 1;
      }
      ++j;
      continue;
    }
    while (j < x.size() && !is_space(x[j]) && x[j] != '=' && x[j] != '/' && x[j] != '>') ++j;
    while (j < x.size() && is_space(x[j])) ++j;
    if (j >= x.size() || x[j] != '=') continue;
    ++j;
    while (j < x.size() && is_space(x[j])) ++j;
    if (j < x.size() && (x[j] == '"' || x[j] == '\'')) {
      const std::size_t close = x.find(x[j], j + 1);
      j = close == std::string_view::npos ? x.size() : close + 1;
    } else {
      while (j < x.size() && !is_space(x[j]) && x[j] != '/' && x[j] != '>') ++j;
    }
  }
  return x.size();
}

}  // namespace

std::string check_xml_text(std::string_view x) {
  for (std::size_t i = 0; i < x.size();) {
    const auto c = static_cast<unsigned char>(x[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      return at_line(x, i, "control character " + hex(c) + " (not allowed in XML)");
    }
    const std::size_t n = utf8_sequence_length(x, i);
    if (n == 0) {
      return at_line(x, i,
                     "byte " + hex(c) + " at offset " + std::to_string(i) +
                         " is not valid UTF-8 (a URDF is UTF-8 text)");
    }
    i += n;
  }
  // The nesting depth, markup read as TinyXML reads it, so that this count is never below
  // the depth TinyXML's recursion reaches (an end tag TinyXML does not accept stops it).
  std::size_t depth = 0;
  for (std::size_t i = x.find('<'); i != std::string_view::npos; i = x.find('<', i)) {
    const std::string_view rest = x.substr(i);
    std::size_t end = std::string_view::npos;
    if (rest.starts_with("<!--")) {
      end = x.find("-->", i + 4);
      if (end != std::string_view::npos) end += 2;
    } else if (rest.starts_with("<![CDATA[")) {
      end = x.find("]]>", i + 9);
      if (end != std::string_view::npos) end += 2;
    } else if (rest.starts_with("</")) {
      if (depth > 0) --depth;
      end = x.find('>', i);
    } else if (rest.size() > 1 && starts_name(rest[1])) {
      bool empty = false;
      end = end_of_start_tag(x, i, empty);
      if (!empty && ++depth > kMaxXmlDepth) {
        return at_line(x, i,
                       "elements nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
      }
    } else if (rest.size() > 1 && rest[1] == '?') {
      bool empty = false;  // <?xml ...?>: TinyXML reads its attributes (quotes hide '>')
      end = end_of_start_tag(x, i, empty);
    } else {
      end = x.find('>', i);  // <!DOCTYPE ...> and the like: up to the first '>'
    }
    if (end == std::string_view::npos || end >= x.size()) break;
    i = end + 1;
  }
  return "";
}

std::string find_joint_loop(const std::string& xml) {
  struct Edge {
    std::string joint, parent, child;
  };
  std::vector<Edge> edges;
  // The joints as urdfdom's parseURDF reads them: the <joint> children of the first
  // <robot>, each with the link attributes of its first <parent> and <child>.
  TiXmlDocument document;
  document.Parse(xml.c_str());
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return "";  // urdfdom refuses it without building a tree
  const auto link_of = [](const TiXmlElement* joint, const char* role) {
    const TiXmlElement* element = joint->FirstChildElement(role);
    const char* link = element != nullptr ? element->Attribute("link") : nullptr;
    return std::string(link != nullptr ? link : "");
  };
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    edges.push_back(
        {name != nullptr ? name : "", link_of(joint, "parent"), link_of(joint, "child")});
  }
  // Kahn's algorithm: the links left with a parent once every root has been peeled off
  // lie on (or below) a loop.
  std::map<std::string, int> parents;
  std::map<std::string, std::vector<std::size_t>> children;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].parent.empty() || edges[e].child.empty()) continue;
    if (edges[e].parent == edges[e].child) {
      return "joint '" + edges[e].joint + "' has link '" + edges[e].parent +
             "' as both its parent and its child";
    }
    ++parents[edges[e].child];
    parents.try_emplace(edges[e].parent, 0);
    children[edges[e].parent].push_back(e);
  }
  std::vector<std::string> ready;
  for (const auto& [link, count] : parents) {
    if (count == 0) ready.push_back(link);
  }
  while (!ready.empty()) {
    const std::string link = ready.back();
    ready.pop_back();
    for (const std::size_t e : children[link]) {
      if (--parents[edges[e].child] == 0) ready.push_back(edges[e].child);
    }
  }
  // Every link left has a parent left: walking up through them must come back to a link
  // already seen, which lies on a loop.
  std::map<std::string, std::vector<std::size_t>> parent_edges;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (!edges[e].parent.empty() && !edges[e].child.empty()) {
      parent_edges[edges[e].child].push_back(e);
    }
  }
  for (const auto& [start, count] : parents) {
    if (count == 0) continue;
    std::map<std::string, std::size_t> seen;  // link -> the edge taken up from it
    std::string link = start;
    while (!seen.count(link)) {
      std::size_t up = edges.size();
      for (const std::size_t e : parent_edges[link]) {
        if (parents[edges[e].parent] > 0) up = e;
      }
      if (up == edges.size()) break;  // cannot happen: every link left has a parent left
      seen[link] = up;
      link = edges[up].parent;
    }
    if (seen.count(link)) {
      const Edge& e = edges[seen[link]];
      return "joint '" + e.joint + "' (parent '" + e.parent + "', child '" + e.child +
             "') is part of a loop of joints";
    }
  }
  return "";
}

// urdfdom reports XML syntax errors without a position (TinyXML's "Error reading end
// tag."). This coarse well-formedness scan names the line of the first problem it finds:
// an unterminated tag or comment, a mismatched or stray end tag, text or a second element
// outside the root, or elements still open at the end of the file. "" if it finds none.
std::string locate_xml_error(std::string_view x) {
  struct Open {
    std::string name;
    std::size_t line;
  };
  std::vector<Open> open;
  std::size_t line = 1;
  std::size_t i = 0;
  bool root_seen = false;
  const auto advance_to = [&](std::size_t j) {
    line += static_cast<std::size_t>(std::count(x.begin() + static_cast<std::ptrdiff_t>(i),
                                                x.begin() + static_cast<std::ptrdiff_t>(j), '\n'));
    i = j;
  };
  const auto at = [](std::size_t l, const std::string& what) {
    return "line " + std::to_string(l) + ": " + what;
  };
  const auto skip_to = [&](std::string_view end, std::size_t from, const char* what,
                           std::string& error) {
    const std::size_t e = x.find(end, from);
    if (e == std::string_view::npos) {
      error = at(line, std::string("unterminated ") + what);
      return false;
    }
    advance_to(e + end.size());
    return true;
  };
  while (i < x.size()) {
    std::size_t lt = x.find('<', i);
    if (lt == std::string_view::npos) lt = x.size();
    if (open.empty()) {
      for (std::size_t k = i; k < lt; ++k) {
        if (!is_space(x[k])) {
          advance_to(k);
          return at(line, "text outside the root element");
        }
      }
    }
    advance_to(lt);
    if (i >= x.size()) break;
    std::string error;
    const std::string_view rest = x.substr(i);
    if (rest.starts_with("<!--")) {
      if (!skip_to("-->", i + 4, "comment", error)) return error;
      continue;
    }
    if (rest.starts_with("<![CDATA[")) {
      if (!skip_to("]]>", i + 9, "CDATA section", error)) return error;
      continue;
    }
    if (rest.starts_with("<?")) {
      if (!skip_to("?>", i + 2, "processing instruction", error)) return error;
      continue;
    }
    if (rest.starts_with("<!")) {
      if (!skip_to(">", i + 2, "declaration", error)) return error;
      continue;
    }
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < x.size(); ++j) {
      const char c = x[j];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>' || c == '<') {
        break;
      }
    }
    if (j >= x.size() || x[j] != '>') return at(line, "tag not closed by '>'");
    std::string_view tag = x.substr(i + 1, j - i - 1);
    const bool closing = tag.starts_with('/');
    if (closing) tag.remove_prefix(1);
    const bool empty_element = !closing && tag.ends_with('/');
    std::size_t name_end = 0;
    while (name_end < tag.size() && !is_space(tag[name_end]) && tag[name_end] != '/') ++name_end;
    const std::string name(tag.substr(0, name_end));
    const auto c0 = name.empty() ? '\0' : name[0];
    if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z') || c0 == '_' || c0 == ':')) {
      return at(line, "'<' not followed by an element name");
    }
    if (closing) {
      if (open.empty()) return at(line, "</" + name + "> closes no open element");
      if (open.back().name != name) {
        return at(line, "</" + name + "> closes <" + open.back().name + "> opened at line " +
                            std::to_string(open.back().line));
      }
      open.pop_back();
    } else {
      if (open.empty() && root_seen) return at(line, "a second root element <" + name + ">");
      root_seen = true;
      if (!empty_element) open.push_back({name, line});
    }
    advance_to(j + 1);
  }
  if (!open.empty()) {
    std::string list;
    for (auto it = open.rbegin(); it != open.rend(); ++it) {
      list += (list.empty() ? "" : ", ") +
              ("<" + it->name + "> (line " + std::to_string(it->line) + ")");
    }
    return at(line, "the file ends inside " + list);
  }
  if (!root_seen) return at(line, "no element at all");
  return "";
}

}  // namespace ppfc::kinematics::detail
