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

constexpr const char* kRelativeNames =
    " (its relative file names are read from the current folder: run ppfc view where "
    "ppfc simulate ran)";

// The folder and its scenario.json, checked.
std::filesystem::path run_scenario_file(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) {
    throw ViewError(dir.string() + ": not a folder (give the --out folder of `ppfc simulate`)");
  }
  const std::filesystem::path file = dir / "scenario.json";
  if (!std::filesystem::exists(file)) {
    throw ViewError(file.string() + ": missing (`ppfc simulate --out DIR` writes it)");
  }
  return file;
}

std::filesystem::path write_page(const std::filesystem::path& dir, const sim::Scenario& scenario,
                                 const sim::World& world, const ViewOptions& options) {
  const nlohmann::json summary = read_json(dir / "summary.json");
  const RunLog log = read_log(dir / "log.csv", view_columns(world.chain.num_joints()));
  std::string data = view_data(scenario, world, log, summary, options).dump();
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

}  // namespace

std::filesystem::path write_view(const std::filesystem::path& dir,
                                 const problems::CostTermRegistry& registry,
                                 const ViewOptions& options) {
  const std::filesystem::path scenario_file = run_scenario_file(dir);
  // The file names in it (URDF, path, scans) are as `ppfc simulate` resolved them:
  // absolute or relative to the folder it ran in, not to the run folder.
  try {
    const sim::Scenario scenario =
        sim::parse_scenario(read_text(scenario_file), scenario_file.string(),
                            std::filesystem::current_path(), registry);
    auto nominal = sim::make_nominal_surface(scenario);
    auto truth = sim::make_true_surface(scenario, nominal);
    // The start configuration is not needed: the log has every q.
    const sim::World world{sim::make_chain(scenario),
                           std::move(nominal),
                           std::move(truth),
                           sim::make_path(scenario),
                           {},
                           {}};
    return write_page(dir, scenario, world, options);
  } catch (const ViewError&) {
    throw;
  } catch (const std::exception& e) {
    // A parse error names the file already; others (URDF, scan files) do not.
    const std::string what = e.what();
    const std::string name = scenario_file.string();
    throw ViewError((what.rfind(name, 0) == 0 ? what : name + ": " + what) + kRelativeNames);
  }
}

std::filesystem::path write_view(const std::filesystem::path& dir, const sim::Scenario& scenario,
                                 const sim::World& world, const ViewOptions& options) {
  run_scenario_file(dir);
  return write_page(dir, scenario, world, options);
}

}  // namespace ppfc::view
