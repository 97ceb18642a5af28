# ppfc_view: the 3D page of a run (view.html, docs/view.md). three.js comes from the npm
# registry: web/package.json pins it, web/package-lock.json locks it, and `npm ci` in web/
# (scripts/install-deps.sh) puts it into web/node_modules (git-ignored). The build embeds
# it and the page's own files into the program (embed.cmake), so view.html is one
# self-contained file that works offline.
set(PPFC_VIEW_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(PPFC_THREE ${PPFC_VIEW_WEB}/node_modules/three)
if(NOT EXISTS ${PPFC_THREE}/build/three.module.min.js)
  # A tree configured before three.js was installed (e.g. after a merge): install it
  # from the lock file now rather than fail.
  find_program(PPFC_NPM npm)
  if(PPFC_NPM)
    message(STATUS "three.js missing: npm ci in ${PPFC_VIEW_WEB}")
    execute_process(COMMAND ${PPFC_NPM} ci --no-audit --no-fund
                    WORKING_DIRECTORY ${PPFC_VIEW_WEB} RESULT_VARIABLE npm_result)
  endif()
  if(NOT EXISTS ${PPFC_THREE}/build/three.module.min.js)
    message(FATAL_ERROR "${PPFC_THREE}/build/three.module.min.js not found: the 3D view "
      "needs three.js from the npm registry; run scripts/install-deps.sh (npm ci in "
      "${PPFC_VIEW_WEB}, needs npm)")
  endif()
endif()
file(READ ${PPFC_THREE}/package.json three_package)
string(JSON PPFC_THREE_VERSION GET "${three_package}" version)

set(view_asset_names three_module orbit_controls page_html page_js page_css)
set(view_asset_files ${PPFC_THREE}/build/three.module.min.js
  ${PPFC_THREE}/examples/jsm/controls/OrbitControls.js
  ${PPFC_VIEW_WEB}/view.html ${PPFC_VIEW_WEB}/view.js ${PPFC_VIEW_WEB}/view.css)
set(view_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
add_custom_command(OUTPUT ${view_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${view_assets_cpp} "-DNAMES=${view_asset_names}"
          "-DINPUTS=${view_asset_files}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${view_asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding three.js ${PPFC_THREE_VERSION} and the view page" VERBATIM)

add_library(ppfc_view STATIC src/run_files.cpp src/view_data.cpp src/write_view.cpp
  ${view_assets_cpp})
target_include_directories(ppfc_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(ppfc_view PRIVATE PPFC_THREE_VERSION="${PPFC_THREE_VERSION}")
target_link_libraries(ppfc_view PUBLIC ppfc::sim PRIVATE ppfc_plot nlohmann_json::nlohmann_json
  ppfc_warnings)
