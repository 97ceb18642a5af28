# Finds ppfc's dependencies (all Debian 12 packages, see scripts/install-deps.sh) and
# provides imported targets for the two that ship no CMake package. Used by the build
# and, installed, by ppfcConfig.cmake for consumers.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Ipopt: pkg-config only (headers under coin/, needs HAVE_CSTDDEF). Its headers are
# marked SYSTEM so that their -Wunused-parameter noise does not trip -Werror.
if(NOT TARGET ppfc_dep::ipopt)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PPFC_IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)
  add_library(ppfc_dep::ipopt INTERFACE IMPORTED GLOBAL)
  target_link_libraries(ppfc_dep::ipopt INTERFACE PkgConfig::PPFC_IPOPT)
  set_target_properties(PkgConfig::PPFC_IPOPT PROPERTIES SYSTEM TRUE)
  get_target_property(_ipopt_inc PkgConfig::PPFC_IPOPT INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(ppfc_dep::ipopt SYSTEM INTERFACE ${_ipopt_inc})
endif()

# SuiteSparse 5.12: neither CMake config nor pkg-config in Debian 12.
if(NOT TARGET ppfc_dep::cholmod)
  find_path(PPFC_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  set(_ss_libs)
  foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
    find_library(PPFC_SS_${lib}_LIBRARY ${lib} REQUIRED)
    list(APPEND _ss_libs ${PPFC_SS_${lib}_LIBRARY})
  endforeach()
  add_library(ppfc_dep::cholmod INTERFACE IMPORTED GLOBAL)
  target_include_directories(ppfc_dep::cholmod SYSTEM INTERFACE ${PPFC_CHOLMOD_INCLUDE_DIR})
  target_link_libraries(ppfc_dep::cholmod INTERFACE ${_ss_libs})
endif()

find_package(urdfdom REQUIRED)  # no version file is shipped: never ask for one
find_package(nlohmann_json 3 REQUIRED)
