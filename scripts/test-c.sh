#!/usr/bin/env bash
# The C and C++ tests of libsslplan (crates/capi), with the system's compilers: CMake
# builds the C test (C99, -Wall -Wextra -Werror, AddressSanitizer + UBSan, static
# library) and the C++ test (C++17 wrapper, shared library); ctest runs both against the
# fixture the Rust API writes. Then the package is installed and examples/cpp, a project
# outside the workspace, is built against it with find_package(sslplan) and run.
# (The header check, include/sslplan.h == a fresh cbindgen generation, is a cargo test.)
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
command -v cmake >/dev/null || missing+=(cmake)
command -v cc >/dev/null || missing+=(gcc)
command -v c++ >/dev/null || missing+=(g++)
if ((${#missing[@]})); then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
    else
        echo "test-c.sh: needs ${missing[*]}" >&2
        exit 1
    fi
fi

build=target/capi-cmake
cmake -S . -B "$build/test" -DSSLPLAN_BUILD_TESTS=ON
cmake --build "$build/test" -j 2
(cd "$build/test" && ctest --output-on-failure)

rm -rf "$build/prefix"
cmake --install "$build/test" --prefix "$build/prefix"
cmake -S examples/cpp -B "$build/example" -DCMAKE_PREFIX_PATH="$PWD/$build/prefix"
cmake --build "$build/example" -j 2
"$build/example/plan_team"
