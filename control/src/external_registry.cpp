#include "ppfc/control/external_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ppfc::control {

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}
}  // namespace

void ExternalControllerRegistry::add(const std::string& kind, ExternalControllerFactory factory,
                                     std::string description) {
  const auto& builtin = builtin_external_kinds();
  if (kind.empty()) throw std::invalid_argument("external controller: empty kind name");
  if (std::find(builtin.begin(), builtin.end(), kind) != builtin.end()) {
    throw std::invalid_argument("external controller '" + kind + "': a built-in kind");
  }
  if (!factory) throw std::invalid_argument("external controller '" + kind + "': no factory");
  if (!entries_.emplace(kind, Entry{std::move(factory), std::move(description)}).second) {
    throw std::invalid_argument("external controller '" + kind + "': already registered");
  }
}

std::unique_ptr<ExternalController> ExternalControllerRegistry::create(
    const std::string& kind, const ExternalParameters& params) const {
  const auto it = entries_.find(kind);
  if (it == entries_.end()) {
    throw std::invalid_argument("unknown external controller \"" + kind +
                                "\" (registered: " + joined(names()) + ")");
  }
  std::unique_ptr<ExternalController> controller = it->second.factory(params);
  if (!controller) {
    throw std::invalid_argument("external controller '" + kind + "': its factory returned null");
  }
  return controller;
}

std::vector<std::string> ExternalControllerRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

const std::string& ExternalControllerRegistry::description(const std::string& kind) const {
  const auto it = entries_.find(kind);
  if (it == entries_.end()) {
    throw std::invalid_argument("unknown external controller \"" + kind + "\"");
  }
  return it->second.description;
}

void ExternalControllerRegistry::check_parameters(const std::string& kind,
                                                  const ExternalParameters& params,
                                                  const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : params) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw std::invalid_argument("external controller '" + kind + "': unknown parameter '" + key +
                                  "' (known: " + joined(allowed) + ")");
    }
    if (!std::isfinite(value)) {
      throw std::invalid_argument("external controller '" + kind + "': parameter '" + key +
                                  "' is not finite");
    }
  }
}

}  // namespace ppfc::control
