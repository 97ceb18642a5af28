# cmake -P script: install BUILD_DIR to WORK_DIR/prefix; configure and build against it
# SOURCE_DIR/examples (running every example executable), the components check (a
# consumer of nlp + gpsqp only, on a machine without the other dependencies), the MuJoCo
# component (WITH_MUJOCO), the header check (every public header compiles on its own)
# and the tutorial's plugin.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/build
  -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring examples against the installed package failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building examples against the installed package failed (${rc})")
endif()
# build_against_package(name source build extra-args...): configure and build an outside project.
function(build_against_package name src bin)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${src} -B ${bin}
    -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" ${ARGN}
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: configuring against the installed package failed (${rc})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${bin} -j2 RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: building against the installed package failed (${rc})")
  endif()
endfunction()
set(tests_install ${SOURCE_DIR}/tests/install)
build_against_package(components ${tests_install}/components ${WORK_DIR}/components
  -DHS071_SOURCE=${SOURCE_DIR}/examples/hs071/main.cpp)
foreach(exe components_hs071 components_registry)
  execute_process(COMMAND ${WORK_DIR}/components/${exe} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${exe} failed (${rc})")
  endif()
endforeach()
# The MuJoCo plant as a component (find_package(ppfc COMPONENTS sim_mujoco)), where the
# build has it (WITH_MUJOCO).
if(WITH_MUJOCO)
  build_against_package(mujoco ${tests_install}/mujoco ${WORK_DIR}/mujoco)
  execute_process(COMMAND ${WORK_DIR}/mujoco/mujoco_component_hold RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mujoco_component_hold failed (${rc})")
  endif()
endif()
# The tutorial's plugin, extracted verbatim from docs/tutorial-new-cost-term.md, built
# against the package and run by the installed program: the scenario naming its term is
# refused without --plugin and runs with it.
include(${tests_install}/extract_tutorial.cmake)
extract_tutorial(${SOURCE_DIR}/docs/tutorial-new-cost-term.md ${WORK_DIR}/tutorial)
build_against_package(tutorial ${WORK_DIR}/tutorial ${WORK_DIR}/tutorial/build)
set(ppfc_program ${prefix}/bin/ppfc)
execute_process(COMMAND ${ppfc_program} simulate --quiet --duration 2
  --scenario ${WORK_DIR}/tutorial/lead_angle.json
  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 1 OR NOT err MATCHES "unknown cost term \"lead_angle\"")
  message(FATAL_ERROR "without --plugin: expected the unknown term refused, got ${rc}: ${err}")
endif()
execute_process(COMMAND ${ppfc_program} simulate --quiet --duration 2
  --plugin ${WORK_DIR}/tutorial/build/liblead_angle.so
  --scenario ${WORK_DIR}/tutorial/lead_angle.json --out ${WORK_DIR}/tutorial/run
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# 2 s of the 91 s path: not completed (3, "timeout", not a safe stop), no limit crossed.
if(NOT rc EQUAL 3 OR NOT out MATCHES "NOT completed: timeout"
   OR NOT out MATCHES "position 0, velocity 0, acceleration 0")
  message(FATAL_ERROR "with --plugin: exit ${rc}\n${out}\n${err}")
endif()
file(READ ${WORK_DIR}/tutorial/run/scenario.json resolved)
if(NOT resolved MATCHES "\"lead_angle\"")
  message(FATAL_ERROR "the run's scenario.json does not list lead_angle")
endif()
if(NOT resolved MATCHES "\"deadband_height\"")
  message(FATAL_ERROR "the run's scenario.json does not select deadband_height")
endif()
message(STATUS "tutorial plugin: built from the tutorial's text and run by ppfc simulate --plugin")

# Compile-only, so once is enough: the sanitizer build skips it.
if(CHECK_HEADERS)
  build_against_package(headers ${tests_install}/headers ${WORK_DIR}/headers
    -DPPFC_INCLUDE_DIR=${prefix}/include)
endif()

file(GLOB_RECURSE exes LIST_DIRECTORIES false ${WORK_DIR}/build/*/example_*)
if(NOT exes)
  message(FATAL_ERROR "no example executables were built")
endif()
foreach(exe ${exes})
  if(NOT IS_DIRECTORY ${exe})
    message(STATUS "running ${exe}")
    execute_process(COMMAND ${exe} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${exe} failed (${rc})")
    endif()
  endif()
endforeach()
