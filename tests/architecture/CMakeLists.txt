# The include graph follows the layering of docs/architecture.md (no upward includes,
# no circles).
add_test(NAME architecture.include_layers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
