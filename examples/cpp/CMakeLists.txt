# A project outside the sslplan workspace that uses the installed package:
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=<sslplan install prefix>
#   cmake --build build/example && build/example/plan_team
# Without an installed package, -DSSLPLAN_SOURCE_DIR=<sslplan checkout> builds it from
# source with add_subdirectory instead (cargo is needed at build time either way).
cmake_minimum_required(VERSION 3.16)
project(sslplan_example LANGUAGES CXX)

set(SSLPLAN_SOURCE_DIR "" CACHE PATH "sslplan checkout to add_subdirectory instead of find_package")
if(SSLPLAN_SOURCE_DIR)
  add_subdirectory("${SSLPLAN_SOURCE_DIR}" sslplan)
else()
  find_package(sslplan 0.1 REQUIRED)
endif()

add_executable(plan_team plan_team.cpp)
set_target_properties(plan_team PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(plan_team PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(plan_team PRIVATE sslplan::sslplan)
