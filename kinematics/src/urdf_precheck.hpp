// Checks on a URDF's text before any XML parser reads it (urdf_precheck.cpp). Each
// returns "" when it finds nothing, else the first problem ("line N: ...").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ppfc::kinematics::detail {

// Far deeper than any URDF (robot > link > visual > geometry > mesh is 5), far shallower
// than what would exhaust the stack of TinyXML's recursive parser.
inline constexpr std::size_t kMaxXmlDepth = 100;

// UTF-8 without control characters, and no element nested deeper than kMaxXmlDepth.
std::string check_xml_text(std::string_view xml);

// Joints whose parent/child links form a loop (a -> b -> a, or a joint from a link to
// itself), read from the document as urdfdom reads it. Only for text that passed
// check_xml_text.
std::string find_joint_loop(const std::string& xml);

// The line of the first well-formedness problem (an unterminated tag or comment, a
// mismatched or stray end tag, text or a second element outside the root, elements still
// open at the end): urdfdom reports TinyXML's errors without a position.
std::string locate_xml_error(std::string_view xml);

}  // namespace ppfc::kinematics::detail
