# ppfc::kinematics: serial chains from URDF (urdfdom), forward kinematics, geometric
# Jacobian and second-order terms; the Franka Emika Panda of robots/panda.urdf embedded.

# Embed robots/panda.urdf as a raw string literal (re-configured when the file changes).
set(PPFC_PANDA_URDF ${PROJECT_SOURCE_DIR}/robots/panda.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PPFC_PANDA_URDF})
file(READ ${PPFC_PANDA_URDF} PPFC_PANDA_URDF_TEXT)
string(FIND "${PPFC_PANDA_URDF_TEXT}" ")ppfc_urdf\"" _ppfc_delim)
if(NOT _ppfc_delim EQUAL -1)
  message(FATAL_ERROR "${PPFC_PANDA_URDF} contains the raw-string delimiter )ppfc_urdf\"")
endif()
configure_file(src/panda_urdf_text.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/panda_urdf_text.hpp @ONLY)

ppfc_add_library(kinematics
  SOURCES src/chain.cpp src/evaluate.cpp src/panda.cpp src/text_file.cpp src/urdf_extensions.cpp
          src/urdf_precheck.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model console_bridge::console_bridge ppfc_dep::tinyxml)
target_include_directories(ppfc_kinematics PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

install(FILES ${PPFC_PANDA_URDF} ${PROJECT_SOURCE_DIR}/robots/ur5e.urdf
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ppfc/robots)
