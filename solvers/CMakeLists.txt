# The solver backends, one library each, both implementing the contract of
# nlp/include/ppfc/nlp/solver.hpp:
#   ppfc::ipopt  the Ipopt adapter (Ipopt and MUMPS stay private to it)
#   ppfc::gpsqp  the gradient-projection SQP (CHOLMOD stays private to it)
#   ppfc::solvers  an umbrella linking both.
# Each registers itself with nlp::make_solver from a static initialiser. A static
# archive's object is only linked when something refers to it, so each backend tells its
# consumers' linker to keep the registration object (-u <symbol>): linking the target is
# all it takes for make_solver("<name>") to work.
function(ppfc_add_backend name symbol)
  target_link_options(ppfc_${name} INTERFACE "LINKER:--undefined=${symbol}")
endfunction()

foreach(backend ipopt gpsqp)
  if(NOT backend IN_LIST PPFC_SKIP_AREAS)
    add_subdirectory(${backend})
  endif()
endforeach()

add_library(ppfc_solvers INTERFACE)
add_library(ppfc::solvers ALIAS ppfc_solvers)
set_target_properties(ppfc_solvers PROPERTIES EXPORT_NAME solvers)
foreach(backend ipopt gpsqp)
  if(TARGET ppfc_${backend})
    target_link_libraries(ppfc_solvers INTERFACE ppfc::${backend})
  endif()
endforeach()
ppfc_install_component(solvers ppfc_solvers)
