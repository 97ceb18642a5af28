// libFuzzer target: the URDF-to-chain loader (kinematics/src/chain.cpp). Bad input must
// throw ppfc::kinematics::KinematicsError (its documented single exception type);
// anything else escaping, a crash or a sanitizer report is a finding. The base and tip
// links are tried as (base, tip), (panda_link0, panda_link8) and the first and last
// link named in the text; an accepted chain is evaluated at q = 0 (clamped into its
// limits).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/error.hpp"
#include "ppfc/kinematics/evaluate.hpp"

namespace {

// The names of <link name="..."> elements, in order (a crude scan, enough to pick a
// base and a tip the fuzzer can influence).
std::vector<std::string> link_names(std::string_view text) {
  std::vector<std::string> names;
  constexpr std::string_view kKey = "<link name=\"";
  for (std::size_t pos = text.find(kKey); pos != std::string_view::npos && names.size() < 64;
       pos = text.find(kKey, pos + 1)) {
    const std::size_t start = pos + kKey.size();
    const std::size_t end = text.find('"', start);
    if (end == std::string_view::npos) break;
    names.emplace_back(text.substr(start, end - start));
  }
  return names;
}

void try_chain(const std::string& xml, const std::string& base, const std::string& tip) {
  try {
    const ppfc::kinematics::Chain chain = ppfc::kinematics::Chain::from_urdf_string(xml, base, tip);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(chain.num_joints());
    q = q.cwiseMax(chain.position_lower()).cwiseMin(chain.position_upper());
    ppfc::kinematics::ChainData data(chain);
    ppfc::kinematics::compute_jacobian(chain, data, q);
  } catch (const ppfc::kinematics::KinematicsError&) {
    // the documented refusal
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  std::vector<std::pair<std::string, std::string>> pairs = {{"base", "tip"},
                                                            {"panda_link0", "panda_link8"}};
  const std::vector<std::string> names = link_names(xml);
  if (names.size() >= 2) pairs.emplace_back(names.front(), names.back());
  for (const auto& [base, tip] : pairs) try_chain(xml, base, tip);
  return 0;
}
