# cmake -P script: install BUILD_DIR to WORK_DIR/prefix, configure and build
# SOURCE_DIR/examples against it, run every example executable.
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
