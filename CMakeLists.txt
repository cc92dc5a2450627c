# CMake package of libsslplan, the C interface of sslplan (include/sslplan.h) and its
# C++17 wrapper (include/sslplan.hpp). The library is built by cargo: a Rust toolchain
# (1.85 or newer) is needed at build time.
#
#   add_subdirectory(path/to/sslplan)             # or, after `cmake --install`:
#   find_package(sslplan REQUIRED)
#   target_link_libraries(my_ai PRIVATE sslplan::sslplan)
#
# Options: SSLPLAN_SHARED (link libsslplan.so instead of libsslplan.a),
# SSLPLAN_BUILD_TESTS (the C and C++ tests, run by ctest; scripts/test-c.sh).
cmake_minimum_required(VERSION 3.16)
project(sslplan VERSION 0.1.0 LANGUAGES C CXX)

option(SSLPLAN_SHARED "sslplan::sslplan links libsslplan.so instead of libsslplan.a" OFF)
option(SSLPLAN_BUILD_TESTS "Build the C and C++ tests of libsslplan (ctest)" OFF)
set(SSLPLAN_CARGO_TARGET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/target" CACHE PATH
    "Cargo's target directory for building libsslplan")

find_program(SSLPLAN_CARGO cargo HINTS "$ENV{HOME}/.cargo/bin")
if(NOT SSLPLAN_CARGO)
  message(FATAL_ERROR "sslplan: cargo not found; libsslplan is Rust, install a Rust toolchain (rustup)")
endif()

# Release-like builds use cargo's release profile, the others its dev profile.
if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
  set(_sslplan_profile_flag --release)
  set(_sslplan_lib_dir "${SSLPLAN_CARGO_TARGET_DIR}/release")
else()
  set(_sslplan_profile_flag)
  set(_sslplan_lib_dir "${SSLPLAN_CARGO_TARGET_DIR}/debug")
endif()

# cargo decides what is out of date, so it runs on every build (a no-op when nothing
# changed).
add_custom_target(sslplan_cargo ALL
  COMMAND "${SSLPLAN_CARGO}" build -p sslplan-capi --locked ${_sslplan_profile_flag}
          --target-dir "${SSLPLAN_CARGO_TARGET_DIR}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  BYPRODUCTS "${_sslplan_lib_dir}/libsslplan.a" "${_sslplan_lib_dir}/libsslplan.so"
  COMMENT "cargo build -p sslplan-capi ${_sslplan_profile_flag}"
  USES_TERMINAL)

find_package(Threads REQUIRED)
set(_sslplan_include "${CMAKE_CURRENT_SOURCE_DIR}/include")

add_library(sslplan_static STATIC IMPORTED GLOBAL)
set_target_properties(sslplan_static PROPERTIES
  IMPORTED_LOCATION "${_sslplan_lib_dir}/libsslplan.a"
  INTERFACE_INCLUDE_DIRECTORIES "${_sslplan_include}"
  # What the Rust standard library needs from the system (`--print native-static-libs`).
  INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m")
add_dependencies(sslplan_static sslplan_cargo)

add_library(sslplan_shared SHARED IMPORTED GLOBAL)
set_target_properties(sslplan_shared PROPERTIES
  IMPORTED_LOCATION "${_sslplan_lib_dir}/libsslplan.so"
  IMPORTED_SONAME "libsslplan.so"
  INTERFACE_INCLUDE_DIRECTORIES "${_sslplan_include}")
add_dependencies(sslplan_shared sslplan_cargo)

add_library(sslplan INTERFACE)
if(SSLPLAN_SHARED)
  target_link_libraries(sslplan INTERFACE sslplan_shared)
else()
  target_link_libraries(sslplan INTERFACE sslplan_static)
endif()
add_library(sslplan::sslplan ALIAS sslplan)
add_library(sslplan::static ALIAS sslplan_static)
add_library(sslplan::shared ALIAS sslplan_shared)

# Installation: the libraries, both headers and the package files for find_package.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(FILES "${_sslplan_lib_dir}/libsslplan.a" "${_sslplan_lib_dir}/libsslplan.so"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES include/sslplan.h include/sslplan.hpp DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
set(_sslplan_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/sslplan")
configure_package_config_file(cmake/sslplanConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/sslplanConfig.cmake"
  INSTALL_DESTINATION "${_sslplan_cmake_dir}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sslplanConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/sslplanConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/sslplanConfigVersion.cmake"
        DESTINATION "${_sslplan_cmake_dir}")

if(SSLPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(crates/capi/tests/cmake sslplan_tests)
endif()
