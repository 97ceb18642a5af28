# The 3D view (apps/view, docs/view.md).
if(NOT TARGET ppfc_cli)
  return()
endif()

# Its data against independent values (FK, the surfaces) and its errors on bad folders.
ppfc_add_test(ppfc_view_tests SOURCES test_view.cpp
  LIBS ppfc_view ppfc::sim nlohmann_json::nlohmann_json)
add_dependencies(ppfc_view_tests ppfc_cli)
target_include_directories(ppfc_view_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_compile_definitions(ppfc_view_tests PRIVATE PPFC_CLI="$<TARGET_FILE:ppfc_cli>")

# The page in a real browser: headless Chromium (Debian's, scripts/install-deps.sh)
# driven over the DevTools protocol by Node.js with ws (apps/view/web's lock file). The
# browser and Node are not instrumented, and the ppfc run it makes is short, so it runs
# in the sanitizer tree too.
find_program(PPFC_NODE node)
set(PPFC_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium for the 3D view's browser test")
if(PPFC_NODE)
  add_test(NAME view.browser
    COMMAND ${PPFC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
      --ppfc $<TARGET_FILE:ppfc_cli> --chromium ${PPFC_CHROMIUM}
      --web ${PROJECT_SOURCE_DIR}/apps/view/web --work ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(view.browser PROPERTIES TIMEOUT 180 RUN_SERIAL ON)
else()
  message(WARNING "node not found: the 3D view's browser test (view.browser) is not registered")
endif()
