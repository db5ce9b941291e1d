cmake_minimum_required(VERSION 3.22)
project(ogns VERSION 0.1.0 LANGUAGES C CXX)

# ogns: ground-segment orbit determination and GPS duty-cycle planning.
# One library target per layer (see ../shared/docs/architecture.md):
#   ogns_core    Eigen, ERFA, GeographicLib only  (pure algorithms)
#   ogns_ingest  + zlib                           (file formats -> core types)
#   ogns_storage + SQLite / libpq                 (system of record)
#   ogns_api     + nlohmann-json                  (pure HTTP handlers)
#   ogns         + Boost.Asio/Beast, spdlog, CLI11 (the binary, in server/)
# Sources are globbed per directory so that adding a file never needs a
# CMake edit; the dependency edges below are the layering and are checked.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake" "/usr/share/cmake/geographiclib")
include(OgnsLayer)

option(OGNS_BUILD_TESTS "Build the test suites" ON)
option(OGNS_BUILD_BENCH "Build the benchmarks" ON)
option(OGNS_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
find_package(GeographicLib REQUIRED)
find_package(ZLIB REQUIRED)
find_package(SQLite3 REQUIRED)
# libpq: the PostgreSQL backend of storage/ (issue 18, storage/postgres_backend.cpp).
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)
# libcurl (OpenSSL flavour): the HTTP(S) client of scheduled sources (server/source_http_client.h).
find_package(CURL REQUIRED)

add_library(ogns_geographiclib INTERFACE)
target_include_directories(ogns_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(ogns_geographiclib INTERFACE ${GeographicLib_LIBRARIES})

# Warnings as errors on our own targets only.
add_library(ogns_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives on std::string operator+
# under -O2/-O3 (GCC bug 105329, fixed in GCC 13).
target_compile_options(ogns_warnings INTERFACE
  -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Werror
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# Where the shared real data lives (tests skip with a message when absent).
set(OGNS_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Directory holding the shared real data sets")

# Version and build identity, visible to api/ and server/.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  OUTPUT_VARIABLE OGNS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT OGNS_GIT_COMMIT)
  set(OGNS_GIT_COMMIT "unknown")
endif()
configure_file(cmake/ogns_version.h.in "${CMAKE_BINARY_DIR}/generated/ogns_version.h" @ONLY)

if(OGNS_BUILD_FUZZ)
  # Instrument everything the fuzzers link (parsers and core) with ASan/UBSan
  # and coverage. Must precede add_subdirectory(core/ingest/...): compile
  # options apply only to targets created after them.
  add_compile_options(-fsanitize=address,undefined -fsanitize=fuzzer-no-link -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(ingest)
add_subdirectory(storage)
add_subdirectory(api)
add_subdirectory(server)

if(OGNS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OGNS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
