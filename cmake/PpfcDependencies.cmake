# Finds ppfc's third-party dependencies (all Debian 12 packages, scripts/install-deps.sh),
# one macro per dependency, and provides imported targets for the three that ship no CMake
# package. The build calls them all (ppfc_find_all_dependencies); the installed
# ppfcConfig.cmake calls only those of the components a consumer asks for, so that
# find_package(ppfc COMPONENTS nlp gpsqp) works on a machine with Eigen and CHOLMOD only.
# `ppfc_find` is find_package in the build and find_dependency in the package.
macro(ppfc_find)
  if(PPFC_FINDING_FOR_CONSUMER)
    find_dependency(${ARGN})
  else()
    find_package(${ARGN} REQUIRED)
  endif()
endmacro()

# For those found by hand: in the package, a missing one makes find_package(ppfc) fail
# with a message (return() leaves ppfcConfig.cmake); in the build it is an error.
macro(ppfc_dependency_missing what)
  if(PPFC_FINDING_FOR_CONSUMER)
    set(ppfc_FOUND FALSE)
    set(ppfc_NOT_FOUND_MESSAGE "ppfc: ${what} not found (Debian: see scripts/install-deps.sh)")
    return()
  endif()
  message(FATAL_ERROR "${what} not found (scripts/install-deps.sh installs it)")
endmacro()

macro(ppfc_find_eigen)
  if(NOT TARGET Eigen3::Eigen)
    ppfc_find(Eigen3 3.3 NO_MODULE)
  endif()
endmacro()

# Ipopt: pkg-config only (headers under coin/, needs HAVE_CSTDDEF). Its headers are
# marked SYSTEM so that their -Wunused-parameter noise does not trip -Werror.
macro(ppfc_find_ipopt)
  if(NOT TARGET ppfc_dep::ipopt)
    find_package(PkgConfig QUIET)
    if(PkgConfig_FOUND)
      pkg_check_modules(PPFC_IPOPT QUIET IMPORTED_TARGET GLOBAL ipopt)
    endif()
    if(NOT PPFC_IPOPT_FOUND)
      ppfc_dependency_missing("Ipopt (pkg-config module ipopt)")
    endif()
    add_library(ppfc_dep::ipopt INTERFACE IMPORTED GLOBAL)
    target_link_libraries(ppfc_dep::ipopt INTERFACE PkgConfig::PPFC_IPOPT)
    set_target_properties(PkgConfig::PPFC_IPOPT PROPERTIES SYSTEM TRUE)
    get_target_property(_ipopt_inc PkgConfig::PPFC_IPOPT INTERFACE_INCLUDE_DIRECTORIES)
    target_include_directories(ppfc_dep::ipopt SYSTEM INTERFACE ${_ipopt_inc})
  endif()
endmacro()

# SuiteSparse 5.12: neither CMake config nor pkg-config in Debian 12.
macro(ppfc_find_cholmod)
  if(NOT TARGET ppfc_dep::cholmod)
    find_path(PPFC_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
    if(NOT PPFC_CHOLMOD_INCLUDE_DIR)
      ppfc_dependency_missing("SuiteSparse CHOLMOD (cholmod.h)")
    endif()
    set(_ss_libs)
    foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
      find_library(PPFC_SS_${lib}_LIBRARY ${lib})
      if(NOT PPFC_SS_${lib}_LIBRARY)
        ppfc_dependency_missing("SuiteSparse library ${lib}")
      endif()
      list(APPEND _ss_libs ${PPFC_SS_${lib}_LIBRARY})
    endforeach()
    add_library(ppfc_dep::cholmod INTERFACE IMPORTED GLOBAL)
    target_include_directories(ppfc_dep::cholmod SYSTEM INTERFACE ${PPFC_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(ppfc_dep::cholmod INTERFACE ${_ss_libs})
  endif()
endmacro()

macro(ppfc_find_urdfdom)
  if(NOT TARGET urdfdom::urdfdom_model)
    ppfc_find(urdfdom)  # no version file is shipped: never ask for one
  endif()
endmacro()

# TinyXML 2.6 (the parser urdfdom reads with, libtinyxml-dev): kinematics reads a URDF's
# joint graph with it before urdfdom does (kinematics/src/urdf_precheck.cpp). No CMake
# package; its pkg-config file adds nothing to a plain header and library search.
# A library found by its header and its file alone, as the imported target
# ppfc_dep::<name> (PPFC_<NAME>_INCLUDE_DIR, PPFC_<NAME>_LIBRARY in the cache).
macro(ppfc_find_header_and_library name header library what)
  if(NOT TARGET ppfc_dep::${name})
    string(TOUPPER ${name} _ppfc_upper)
    find_path(PPFC_${_ppfc_upper}_INCLUDE_DIR ${header})
    find_library(PPFC_${_ppfc_upper}_LIBRARY ${library})
    if(NOT PPFC_${_ppfc_upper}_INCLUDE_DIR OR NOT PPFC_${_ppfc_upper}_LIBRARY)
      ppfc_dependency_missing("${what}")
    endif()
    add_library(ppfc_dep::${name} INTERFACE IMPORTED GLOBAL)
    target_include_directories(ppfc_dep::${name} SYSTEM
      INTERFACE ${PPFC_${_ppfc_upper}_INCLUDE_DIR})
    target_link_libraries(ppfc_dep::${name} INTERFACE ${PPFC_${_ppfc_upper}_LIBRARY})
  endif()
endmacro()

macro(ppfc_find_tinyxml)
  ppfc_find_header_and_library(tinyxml tinyxml.h tinyxml "TinyXML (tinyxml.h, libtinyxml)")
endmacro()

macro(ppfc_find_json)
  if(NOT TARGET nlohmann_json::nlohmann_json)
    ppfc_find(nlohmann_json 3)
  endif()
endmacro()

# Embree 3 (libembree-dev): the BVH of MeshSurface (rays, closest points). Its CMake
# package defines the target `embree`, wrapped as ppfc_dep::embree.
macro(ppfc_find_embree)
  if(NOT TARGET ppfc_dep::embree)
    ppfc_find(embree 3.13)
    add_library(ppfc_dep::embree INTERFACE IMPORTED GLOBAL)
    target_link_libraries(ppfc_dep::embree INTERFACE embree)
  endif()
endmacro()

# nanoflann (libnanoflann-dev, header only): the kd-tree of PointCloudSurface. Debian's
# CMake package exports nanoflann::nanoflann; a plain header search keeps it simple.
macro(ppfc_find_nanoflann)
  if(NOT TARGET ppfc_dep::nanoflann)
    find_path(PPFC_NANOFLANN_INCLUDE_DIR nanoflann.hpp)
    if(NOT PPFC_NANOFLANN_INCLUDE_DIR)
      ppfc_dependency_missing("nanoflann (nanoflann.hpp)")
    endif()
    add_library(ppfc_dep::nanoflann INTERFACE IMPORTED GLOBAL)
    target_include_directories(ppfc_dep::nanoflann SYSTEM INTERFACE ${PPFC_NANOFLANN_INCLUDE_DIR})
  endif()
endmacro()

# MuJoCo (libmujoco-dev), the physics of ppfc::sim_mujoco. Debian's libmujoco-dev 2.2.2
# ships a mujocoConfig.cmake whose target names a missing include folder
# (/usr/include/libqhull_r/): CMake refuses it. The header and the library are found
# directly instead.
macro(ppfc_find_mujoco)
  ppfc_find_header_and_library(mujoco mujoco/mujoco.h mujoco
    "MuJoCo (mujoco/mujoco.h, libmujoco; Debian: libmujoco-dev)")
endmacro()

# What each component needs of the outside world (the ppfc components it builds on are
# listed in ppfcConfig.cmake.in).
set(PPFC_COMPONENT_DEPENDENCIES_nlp eigen)
set(PPFC_COMPONENT_DEPENDENCIES_kinematics eigen urdfdom tinyxml)
set(PPFC_COMPONENT_DEPENDENCIES_problems eigen)
set(PPFC_COMPONENT_DEPENDENCIES_ipopt ipopt)
set(PPFC_COMPONENT_DEPENDENCIES_gpsqp eigen cholmod)
set(PPFC_COMPONENT_DEPENDENCIES_solvers)
set(PPFC_COMPONENT_DEPENDENCIES_control eigen)
set(PPFC_COMPONENT_DEPENDENCIES_sim json embree nanoflann)
set(PPFC_COMPONENT_DEPENDENCIES_sim_mujoco mujoco)

macro(ppfc_find_all_dependencies)
  foreach(_dep eigen ipopt cholmod urdfdom tinyxml json embree nanoflann)
    cmake_language(CALL ppfc_find_${_dep})
  endforeach()
endmacro()
