#include "urdf_extensions.hpp"

#include <tinyxml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "ppfc/kinematics/error.hpp"

namespace ppfc::kinematics::detail {

namespace {

// The attribute's value as a positive finite number; false when it is absent.
bool positive_attribute(const TiXmlElement& limit, const char* attribute, const std::string& joint,
                        double& value) {
  const char* text = limit.Attribute(attribute);
  if (text == nullptr) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
  if (end == text || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(v) ||
      !(v > 0.0)) {
    throw KinematicsError("joint '" + joint + "': <limit " + attribute + "=\"" + text +
                          "\"> must be a positive finite number");
  }
  value = v;
  return true;
}

}  // namespace

std::map<std::string, ExtensionLimits> read_extension_limits(const std::string& xml) {
  std::map<std::string, ExtensionLimits> out;
  TiXmlDocument document;
  document.Parse(xml.c_str());
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return out;
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const TiXmlElement* limit = joint->FirstChildElement("limit");
    if (name == nullptr || limit == nullptr) continue;
    ExtensionLimits e;
    bool any = positive_attribute(*limit, "drake:acceleration", name, e.acceleration);
    any = positive_attribute(*limit, "ppfc:acceleration", name, e.acceleration) || any;
    any = positive_attribute(*limit, "ppfc:jerk", name, e.jerk) || any;
    if (any) out[name] = e;
  }
  return out;
}

}  // namespace ppfc::kinematics::detail
