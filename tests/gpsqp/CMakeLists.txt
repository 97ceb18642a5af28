set(_gpsqp_libs ppfc::solvers ppfc::nlp ppfc::testing)
ppfc_add_test(test_gpsqp_qp SOURCES test_gpsqp_qp.cpp test_gpsqp_ppfc_qp.cpp test_gpsqp_nlp.cpp LIBS ${_gpsqp_libs})
ppfc_add_test(test_gpsqp_stagewise SOURCES test_gpsqp_stagewise.cpp
  LIBS ppfc::problems ppfc::kinematics ${_gpsqp_libs})
ppfc_add_test(test_gpsqp_hs SOURCES test_gpsqp_hs.cpp LIBS ${_gpsqp_libs})
# Replaces the global allocation functions (ppfc/testing/allocation_counter.hpp): its own
# executable.
ppfc_add_test(test_gpsqp_alloc SOURCES test_gpsqp_alloc.cpp LIBS ${_gpsqp_libs})
ppfc_add_test(test_gpsqp_ocp SOURCES test_gpsqp_ocp.cpp
  LIBS ppfc::control ppfc::problems ppfc::kinematics ${_gpsqp_libs})
