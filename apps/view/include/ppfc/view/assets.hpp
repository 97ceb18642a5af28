#pragma once
// The files view.html is made of, embedded into the program at build time
// (apps/view/embed.cmake): three.js and its OrbitControls addon from the npm registry
// (apps/view/web/package-lock.json pins them), and the page's own template, script and
// style from apps/view/web/.
#include <string_view>

namespace ppfc::view::assets {

extern const std::string_view three_module;    // three/build/three.module.min.js
extern const std::string_view orbit_controls;  // three/examples/jsm/controls/OrbitControls.js
extern const std::string_view page_html;       // web/view.html: the template
extern const std::string_view page_js;         // web/view.js
extern const std::string_view page_css;        // web/view.css

}  // namespace ppfc::view::assets
