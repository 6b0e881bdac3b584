cmake_minimum_required(VERSION 3.25)
project(hstsim VERSION 0.3.0 LANGUAGES CXX)

# Options: the engine always builds; the rest can be switched off for a lean build.
option(HSTSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HSTSIM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(HSTSIM_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
# The Python module (server/python/): Debian's /usr/bin/python3 cannot load a sanitizer-
# instrumented extension, so the asan, tsan and fuzz presets switch it off.
option(HSTSIM_BUILD_PYTHON "Build the hstsim Python module (pybind11, numpy)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The version is written once, in project() above; the code reads it from a generated header
# (/api/health, `hstsim --version`, the WebSocket hello, the OpenAPI document's info.version).
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/hstsim_version.hpp @ONLY)
add_library(hstsim_version INTERFACE)
target_include_directories(hstsim_version INTERFACE ${PROJECT_BINARY_DIR}/generated)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings are a property of our targets, not of the directory (third-party headers stay quiet).
add_library(hstsim_warnings INTERFACE)
target_compile_options(hstsim_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor)

# Every dependency is a Debian package (.ci/apt-packages); found once here for all directories.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.81 REQUIRED CONFIG)  # Beast and Asio, header-only; libboost1.81-dev
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # MATLAB files; libmatio-dev

if(HSTSIM_BUILD_PYTHON)
  # Debian's interpreter, which sees python3-dev, python3-numpy and pybind11-dev (a python3 earlier
  # on PATH, such as a pyenv build, does not).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG REQUIRED)
endif()

add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(assets/controllers)  # the example plugin control laws
add_subdirectory(web ${PROJECT_BINARY_DIR}/web-cmake)  # not build/web: that folder is the served dashboard

if(HSTSIM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(HSTSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
