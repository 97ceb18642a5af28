# ppfc::ipopt — the Ipopt backend of the solver contract.
ppfc_add_library(ipopt
  SOURCES src/ipopt_solver.cpp
  PUBLIC_DEPS ppfc::nlp
  PRIVATE_DEPS ppfc_dep::ipopt)
ppfc_add_backend(ipopt ppfc_ipopt_registered)
