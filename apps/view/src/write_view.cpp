#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "ppfc/view/assets.hpp"
#include "ppfc/view/view.hpp"
#include "run_files.hpp"
#include "view_data.hpp"

namespace ppfc::view {

namespace {

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63u] : '=';
    }
  }
  return out;
}

// Replaces the one `marker` of the template; a template without it is a build error
// of the page's own files, so say which.
void fill(std::string& page, std::string_view marker, std::string_view text) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) {
    throw std::logic_error("apps/view/web/view.html: no marker " + std::string(marker));
  }
  page.replace(at, marker.size(), text);
}

// The page's modules import "three" and its addon by name; the import map resolves
// those names to data: URLs of the embedded files, so nothing is fetched.
std::string import_map() {
  return R"({"imports": {"three": "data:text/javascript;base64,)" + base64(assets::three_module) +
         R"(", "three/addons/OrbitControls.js": "data:text/javascript;base64,)" +
         base64(assets::orbit_controls) + "\"}}";
}

}  // namespace

std::filesystem::path write_view(const std::filesystem::path& dir,
                                 const problems::CostTermRegistry& registry,
                                 const ViewOptions& options) {
  if (!std::filesystem::is_directory(dir)) {
    throw ViewError(dir.string() + ": not a folder (give the --out folder of `ppfc simulate`)");
  }
  const std::filesystem::path scenario_file = dir / "scenario.json";
  if (!std::filesystem::exists(scenario_file)) {
    throw ViewError(scenario_file.string() + ": missing (`ppfc simulate --out DIR` writes it)");
  }
  sim::Scenario scenario;
  try {
    scenario = sim::load_scenario(scenario_file, registry);
  } catch (const std::exception& e) {
    throw ViewError(std::string(e.what()));
  }
  const nlohmann::json summary = read_json(dir / "summary.json");
  const int joints = [&] {
    try {
      return sim::make_chain(scenario).num_joints();
    } catch (const std::exception& e) {
      throw ViewError(scenario_file.string() + ": robot: " + e.what());
    }
  }();
  const RunLog log = read_log(dir / "log.csv", view_columns(joints));
  std::string data;
  try {
    data = view_data(scenario, log, summary, options).dump();
  } catch (const sim::ScenarioError& e) {
    throw ViewError(scenario_file.string() + ": " + e.what());
  }
  // Inside <script>, "</" could end the element early (a scenario name may hold it).
  for (std::size_t at = 0; (at = data.find("</", at)) != std::string::npos; at += 3) {
    data.replace(at, 2, "<\\/");
  }
  std::string title = "ppfc run: ";
  for (const char c : scenario.name) {
    title += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  }
  std::string page(assets::page_html);
  fill(page, "@TITLE@", title);
  fill(page, "/*@CSS@*/", assets::page_css);
  fill(page, "@IMPORTMAP@", import_map());
  fill(page, "/*@JS@*/", assets::page_js);
  fill(page, "@DATA@", data);  // last: the run's text may hold the other markers
  const std::filesystem::path file = dir / "view.html";
  std::ofstream out(file, std::ios::binary);
  out << page;
  if (!out) throw ViewError(file.string() + ": cannot be written");
  return file;
}

}  // namespace ppfc::view
