# graspmc: builds the Rust library through cargo and packages it for C and C++ consumers.
#
#   cmake -S . -B build && cmake --build build && cmake --install build --prefix /usr/local
#
# Targets: GraspMC::graspmc (shared) and GraspMC::graspmc_static, here and in the installed
# package (find_package(GraspMC CONFIG REQUIRED)); pkg-config module `graspmc`.
cmake_minimum_required(VERSION 3.22)

# The version has one source of truth, Cargo.toml.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _graspmc_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
string(REGEX REPLACE "^version = \"([0-9.]+)\"" "\\1" _graspmc_version "${_graspmc_version_line}")
project(GraspMC VERSION ${_graspmc_version} LANGUAGES C CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(GRASPMC_BUILD_TESTS "Build the C and C++ tests of the ABI (ctest)" ${PROJECT_IS_TOP_LEVEL})
option(GRASPMC_SANITIZE "Build the C tests with AddressSanitizer and UBSan" OFF)
option(GRASPMC_VALGRIND "Run each C test under valgrind memcheck" OFF)
option(GRASPMC_OFFLINE "Pass --offline --locked to cargo (vendored sources or a warm cache)" OFF)
set(GRASPMC_CARGO_TARGET_DIR "${CMAKE_BINARY_DIR}/cargo" CACHE PATH
    "CARGO_TARGET_DIR of the cargo build (point it at the crate's target/ to share one build)")
set(GRASPMC_CARGO "cargo" CACHE STRING "The cargo program")

if(GRASPMC_SANITIZE AND GRASPMC_VALGRIND)
  message(FATAL_ERROR "GRASPMC_SANITIZE and GRASPMC_VALGRIND cannot be combined")
endif()

# SONAME rule of build.rs: libgraspmc.so.0.<minor> before 1.0, libgraspmc.so.<major> after.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(GRASPMC_SOVERSION "0.${PROJECT_VERSION_MINOR}")
else()
  set(GRASPMC_SOVERSION "${PROJECT_VERSION_MAJOR}")
endif()
set(GRASPMC_SONAME "libgraspmc.so.${GRASPMC_SOVERSION}")
set(GRASPMC_REALNAME "libgraspmc.so.${PROJECT_VERSION}")

# Native libraries the Rust staticlib needs (`cargo rustc -- --print native-static-libs`).
set(GRASPMC_STATIC_DEPENDENCIES gcc_s util rt pthread m dl c)

set(GRASPMC_CARGO_PROFILE "release" CACHE STRING
    "The cargo profile the library is built with (the tests use `ci`: release with debug assertions)")
# What cargo builds: the library package alone by default, so the workspace's command-line
# program (cli/) and its dependencies are not built. A cargo build resolves the features of the
# dependencies over what it builds, so the tests' build of the library (the dev-dependencies and
# the program's dependencies enable features of shared ones) differs from this one; the test
# script passes the tests' selection (--workspace --all-targets) to reuse that build as is.
set(GRASPMC_CARGO_SELECTION "--package;graspmc;--lib" CACHE STRING
    "The cargo build's package and target selection (a list; the library alone by default)")
set(_cargo_flags --profile "${GRASPMC_CARGO_PROFILE}" ${GRASPMC_CARGO_SELECTION})
list(JOIN GRASPMC_CARGO_SELECTION " " _cargo_selection_text)
if(GRASPMC_OFFLINE)
  list(APPEND _cargo_flags --offline --locked)
endif()
set(_cargo_out "${GRASPMC_CARGO_TARGET_DIR}/${GRASPMC_CARGO_PROFILE}")
set(_lib_dir "${CMAKE_BINARY_DIR}/lib")
file(GLOB_RECURSE _rust_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.rs")

add_custom_command(
  OUTPUT "${_lib_dir}/${GRASPMC_REALNAME}" "${_lib_dir}/libgraspmc.a"
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${GRASPMC_CARGO_TARGET_DIR}"
          ${GRASPMC_CARGO} build ${_cargo_flags}
          --manifest-path "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_lib_dir}"
  COMMAND ${CMAKE_COMMAND} -E copy "${_cargo_out}/libgraspmc.so" "${_lib_dir}/${GRASPMC_REALNAME}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${GRASPMC_REALNAME}" "${_lib_dir}/${GRASPMC_SONAME}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${GRASPMC_SONAME}" "${_lib_dir}/libgraspmc.so"
  COMMAND ${CMAKE_COMMAND} -E copy "${_cargo_out}/libgraspmc.a" "${_lib_dir}/libgraspmc.a"
  DEPENDS ${_rust_sources} "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" "${CMAKE_CURRENT_SOURCE_DIR}/build.rs"
  BYPRODUCTS "${_lib_dir}/${GRASPMC_SONAME}" "${_lib_dir}/libgraspmc.so"
  COMMENT "cargo build --profile ${GRASPMC_CARGO_PROFILE} ${_cargo_selection_text} (graspmc ${PROJECT_VERSION})"
  USES_TERMINAL
  VERBATIM)
add_custom_target(graspmc_cargo ALL DEPENDS "${_lib_dir}/${GRASPMC_REALNAME}" "${_lib_dir}/libgraspmc.a")

find_package(Threads REQUIRED)

add_library(graspmc SHARED IMPORTED GLOBAL)
set_target_properties(graspmc PROPERTIES
  IMPORTED_LOCATION "${_lib_dir}/${GRASPMC_REALNAME}"
  IMPORTED_SONAME "${GRASPMC_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_dependencies(graspmc graspmc_cargo)

add_library(graspmc_static STATIC IMPORTED GLOBAL)
set_target_properties(graspmc_static PROPERTIES
  IMPORTED_LOCATION "${_lib_dir}/libgraspmc.a"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "Threads::Threads;m;dl;rt;util")
add_dependencies(graspmc_static graspmc_cargo)

add_library(GraspMC::graspmc ALIAS graspmc)
add_library(GraspMC::graspmc_static ALIAS graspmc_static)

# Install: the library with its SONAME links, the static archive, the C and C++ headers, the CMake
# package and the pkg-config module.
install(FILES "${_lib_dir}/${GRASPMC_REALNAME}" "${_lib_dir}/${GRASPMC_SONAME}" "${_lib_dir}/libgraspmc.so"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES "${_lib_dir}/libgraspmc.a" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/include/graspmc.h" "${CMAKE_CURRENT_SOURCE_DIR}/include/graspmc.hpp"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

set(GRASPMC_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/GraspMC")
configure_package_config_file(cmake/GraspMCConfig.cmake.in
  "${CMAKE_BINARY_DIR}/GraspMCConfig.cmake"
  INSTALL_DESTINATION "${GRASPMC_CMAKE_DIR}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# Before 1.0 every minor release may break the ABI, so only the same minor is compatible.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_compatibility SameMinorVersion)
else()
  set(_compatibility SameMajorVersion)
endif()
write_basic_package_version_file("${CMAKE_BINARY_DIR}/GraspMCConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_compatibility})
install(FILES "${CMAKE_BINARY_DIR}/GraspMCConfig.cmake" "${CMAKE_BINARY_DIR}/GraspMCConfigVersion.cmake"
        DESTINATION "${GRASPMC_CMAKE_DIR}")

list(TRANSFORM GRASPMC_STATIC_DEPENDENCIES PREPEND "-l" OUTPUT_VARIABLE _libs_private)
list(JOIN _libs_private " " GRASPMC_LIBS_PRIVATE)
file(RELATIVE_PATH GRASPMC_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" GRASPMC_PC_TO_PREFIX "${GRASPMC_PC_TO_PREFIX}")
configure_file(cmake/graspmc.pc.in "${CMAKE_BINARY_DIR}/graspmc.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/graspmc.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

if(GRASPMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(ffi-tests)
endif()
