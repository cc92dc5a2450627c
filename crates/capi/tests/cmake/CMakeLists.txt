# The C and C++ tests of libsslplan (run by ctest; see scripts/test-c.sh). Both compare
# against the fixture that the Rust API writes for the same inputs.
option(SSLPLAN_SANITIZE "Build the C test with AddressSanitizer and UBSan" ON)

set(_fixture "${CMAKE_CURRENT_BINARY_DIR}/fixture.txt")
add_custom_target(sslplan_fixture ALL
  COMMAND "${SSLPLAN_CARGO}" run -q -p sslplan-capi --locked ${_sslplan_profile_flag}
          --target-dir "${SSLPLAN_CARGO_TARGET_DIR}" --example fixture -- "${_fixture}"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  BYPRODUCTS "${_fixture}"
  COMMENT "the Rust API writes the fixture"
  USES_TERMINAL)
add_dependencies(sslplan_fixture sslplan_cargo)

# C99 against the static library, under AddressSanitizer (leaks, invalid accesses).
add_executable(sslplan_test_c ../c/test_capi.c)
set_target_properties(sslplan_test_c PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(sslplan_test_c PRIVATE -Wall -Wextra -Werror -pedantic)
target_include_directories(sslplan_test_c PRIVATE ../c)
target_link_libraries(sslplan_test_c PRIVATE sslplan::static m)
if(SSLPLAN_SANITIZE)
  target_compile_options(sslplan_test_c PRIVATE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(sslplan_test_c PRIVATE -fsanitize=address,undefined)
endif()
add_test(NAME c_api COMMAND sslplan_test_c "${_fixture}")
set_tests_properties(c_api PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")

# C++17 through the wrapper, against the shared library.
add_executable(sslplan_test_cpp ../cpp/test_capi.cpp)
set_target_properties(sslplan_test_cpp PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(sslplan_test_cpp PRIVATE -Wall -Wextra -Werror -pedantic)
target_include_directories(sslplan_test_cpp PRIVATE ../c)
target_link_libraries(sslplan_test_cpp PRIVATE sslplan::shared)
add_test(NAME cpp_api COMMAND sslplan_test_cpp "${_fixture}")
