set(_gpsqp_libs ppfc::solvers ppfc::nlp)
ppfc_add_test(test_gpsqp_qp SOURCES test_gpsqp_qp.cpp test_gpsqp_ppfc_qp.cpp test_gpsqp_nlp.cpp LIBS ${_gpsqp_libs})
if(TARGET ppfc::problems)
  ppfc_add_test(test_gpsqp_hs SOURCES test_gpsqp_hs.cpp LIBS ppfc::problems ${_gpsqp_libs})
endif()
if(TARGET ppfc::problems)
  # Replaces the global operator new: its own executable.
  ppfc_add_test(test_gpsqp_alloc SOURCES test_gpsqp_alloc.cpp LIBS ppfc::problems ${_gpsqp_libs})
endif()
if(TARGET test_gpsqp_alloc)
  # GCC sees malloc/free behind the replaced operators and warns about the pairing.
  target_compile_options(test_gpsqp_alloc PRIVATE -Wno-mismatched-new-delete)
endif()
if(TARGET ppfc::problems AND TARGET ppfc::kinematics AND EXISTS ${PROJECT_SOURCE_DIR}/tests/ocp/ocp_fixture.hpp)
  ppfc_add_test(test_gpsqp_ocp SOURCES test_gpsqp_ocp.cpp
    LIBS ppfc::control ppfc::problems ppfc::kinematics ${_gpsqp_libs})
  target_include_directories(test_gpsqp_ocp PRIVATE ${PROJECT_SOURCE_DIR}/tests/ocp)
endif()
