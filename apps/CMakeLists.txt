find_package(CLI11 REQUIRED)

add_subdirectory(plot)
add_subdirectory(view)

# The ppfc program: one executable, one file per subcommand (cmd_*.cpp), each of which
# registers itself with the CommandRegistry (command.hpp), so adding a command never
# edits main.cpp.
file(GLOB PPFC_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ppfc/cmd_*.cpp)
# `ppfc report`'s parts besides cmd_report.cpp (ppfc/report.hpp).
set(PPFC_REPORT_SOURCES ppfc/report_inputs.cpp ppfc/report_tables.cpp ppfc/report_plots.cpp)
add_executable(ppfc_cli ppfc/main.cpp ${PPFC_COMMAND_SOURCES} ${PPFC_REPORT_SOURCES}
  ppfc/simulate_flags.cpp ppfc/plugins.cpp)
# --plugin: a plugin's references to ppfc resolve against the program's own symbols
# (ppfc/problems/plugin.hpp), so the program exports them.
set_target_properties(ppfc_cli PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(ppfc_cli PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(ppfc_cli PROPERTIES OUTPUT_NAME ppfc)
target_compile_definitions(ppfc_cli PRIVATE PPFC_VERSION="${PROJECT_VERSION}")
target_link_libraries(ppfc_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json ppfc_plot ppfc_view ppfc_warnings)
foreach(lib nlp kinematics solvers problems control sim sim_mujoco)
  if(TARGET ppfc_${lib})
    target_link_libraries(ppfc_cli PRIVATE ppfc::${lib})
  endif()
endforeach()
install(TARGETS ppfc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
