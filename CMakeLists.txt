cmake_minimum_required(VERSION 3.22)
project(rameno VERSION 0.1.0
        DESCRIPTION "Inverse kinematics of an anatomically realistic H-Anim humanoid with a shoulder complex"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RAMENO_BUILD_TESTS "Build the GoogleTest suite" ON)
# Build time (a full build plus the tests must stay well under 15 minutes on two cores): in
# RelWithDebInfo builds every object gets -g1 — line tables and function names, so backtraces,
# gdb's `bt` and profilers still show function and file:line — instead of full -g, whose variable
# locations cost about a quarter of the compile time of the Eigen-heavy files.
# -DRAMENO_FULL_DEBUG_INFO=ON keeps the full -g (or use a Debug build to step through the code).
option(RAMENO_FULL_DEBUG_INFO "Full -g in RelWithDebInfo builds (default: -g1, line tables and function names)" OFF)
if(NOT RAMENO_FULL_DEBUG_INFO)
  add_compile_options($<$<AND:$<CONFIG:RelWithDebInfo>,$<COMPILE_LANGUAGE:CXX>>:-g1>)
endif()
option(RAMENO_BUILD_BENCH "Build the Google Benchmark target" ON)
option(RAMENO_BUILD_BENCH_COMPARE "Build the side-by-side benchmark against Simbody's Assembler (make bench-compare; needs libsimbody-dev)" OFF)
# AddressSanitizer and UndefinedBehaviorSanitizer on everything this project compiles and links (the
# library, the CLI, the tests): `make sanitize` builds build-sanitize/ with it and runs a subset of
# the suite (docs/RELIABILITY.md). Any finding stops the program (-fno-sanitize-recover=all).
option(RAMENO_SANITIZE "Build with -fsanitize=address,undefined (make sanitize)" OFF)
if(RAMENO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# libFuzzer targets for every reader (tests/fuzz, docs/RELIABILITY.md "Fuzzing"); clang only.
# `make fuzz` builds build-fuzz/ with it. The library is instrumented for coverage-guided fuzzing
# and checked by AddressSanitizer and UndefinedBehaviorSanitizer (any finding stops the input);
# the targets add libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt).
option(RAMENO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; make fuzz)" OFF)
if(RAMENO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAMENO_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # RAMENO_FUZZ_COVERAGE: the same targets for a source-coverage report of their corpora (make
  # fuzz-coverage): clang's -fprofile-instr-generate instead of the sanitizers.
  option(RAMENO_FUZZ_COVERAGE "Build the fuzz targets with -fprofile-instr-generate -fcoverage-mapping" OFF)
  if(RAMENO_FUZZ_COVERAGE)
    add_compile_options(-fprofile-instr-generate -fcoverage-mapping)
    add_link_options(-fprofile-instr-generate)
  else()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  endif()
endif()
option(RAMENO_BUILD_APPS "Build the rameno command-line tool" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)

add_library(rameno_warnings INTERFACE)
target_compile_options(rameno_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers)

# One static library per module (the folder names are the architecture, docs/ARCHITECTURE.md).
# rameno_add_module(<name> [DEPS <targets>...]) builds src/<name>/*.cpp into rameno_<name>.
set(RAMENO_MODULE_TARGETS "")
function(rameno_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(tgt rameno_${name})
  if(srcs)
    add_library(${tgt} STATIC ${srcs})
    target_link_libraries(${tgt} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:rameno_warnings>)
    set_target_properties(${tgt} PROPERTIES POSITION_INDEPENDENT_CODE ON
                          UNITY_BUILD ${RAMENO_UNITY} UNITY_BUILD_BATCH_SIZE ${RAMENO_UNITY_BATCH})
    target_include_directories(${tgt} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  else()
    add_library(${tgt} INTERFACE)
    target_link_libraries(${tgt} INTERFACE ${ARG_DEPS})
    target_include_directories(${tgt} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  endif()
  add_library(rameno::${name} ALIAS ${tgt})
  set(RAMENO_MODULE_TARGETS ${RAMENO_MODULE_TARGETS} ${tgt} PARENT_SCOPE)
endfunction()

# Unity builds: each module's files are compiled a few at a time in one translation unit, so the
# headers they share (Eigen, fmt, CLI11 and its templates) are parsed and instantiated once a batch
# instead of once a file. docs/ARCHITECTURE.md ("Build") gives the measurements.
option(RAMENO_UNITY "Compile the library modules and the CLI as unity builds (batches of files)" ON)
set(RAMENO_UNITY_BATCH 16 CACHE STRING "Files per unity translation unit")

# The order is the layering (docs/ARCHITECTURE.md): each module sees only those above it.
rameno_add_module(core)
rameno_add_module(math    DEPS rameno_core Eigen3::Eigen)
rameno_add_module(model   DEPS rameno_math)
rameno_add_module(anatomy DEPS rameno_model)
# mocap: marker data and its binding to a model; it needs no DOF model (the simulator is sim's).
rameno_add_module(mocap   DEPS rameno_math rameno_model PRIVATE_DEPS fmt::fmt)
# sim synthesises ground-truth trials: a subject posed through its DOF model and the shoulder rhythm.
rameno_add_module(sim     DEPS rameno_mocap rameno_anatomy rameno_model rameno_math)
rameno_add_module(ik      DEPS rameno_model rameno_anatomy rameno_mocap TBB::tbb)
# eval compares solutions with the simulator's ground truth (eval/truth_errors.hpp, eval/realism.hpp).
rameno_add_module(eval    DEPS rameno_ik rameno_sim)
# io: file formats only. It reads JSON files (marker sets, chain files) privately; no public header sees JSON.
# It reads and writes the simulator's truth and motion curves (io/truth.hpp, io/motion_curves.hpp).
rameno_add_module(io      DEPS rameno_model rameno_mocap rameno_anatomy rameno_sim PRIVATE_DEPS pugixml::pugixml nlohmann_json::nlohmann_json fmt::fmt)
# report: summaries, exports, experiment tables and plots; the only module that writes JSON reports.
rameno_add_module(report  DEPS rameno_io rameno_eval rameno_ik PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)
# pipeline: the jobs from files to files (solve, calibration, experiment) that the CLI and other front ends run.
rameno_add_module(pipeline DEPS rameno_report rameno_io rameno_ik PRIVATE_DEPS fmt::fmt)

# Eigen is most of what a library file parses (1-2 s of CPU each): one precompiled header, made for
# math and reused by every module above it (same flags), saves about a third of a library build.
option(RAMENO_PCH "A precompiled header (Eigen and the standard library) for the library modules" ON)
set(RAMENO_PCH_HEADERS <Eigen/Dense> <Eigen/Geometry> <algorithm> <cmath> <optional> <string> <vector>)
if(RAMENO_PCH)
  target_precompile_headers(rameno_math PRIVATE ${RAMENO_PCH_HEADERS})
  foreach(tgt ${RAMENO_MODULE_TARGETS})
    get_target_property(kind ${tgt} TYPE)
    if(NOT tgt STREQUAL "rameno_math" AND NOT tgt STREQUAL "rameno_core" AND kind STREQUAL "STATIC_LIBRARY")
      target_precompile_headers(${tgt} REUSE_FROM rameno_math)
    endif()
  endforeach()
endif()

add_library(rameno INTERFACE)
target_link_libraries(rameno INTERFACE ${RAMENO_MODULE_TARGETS})
add_library(rameno::rameno ALIAS rameno)

if(RAMENO_BUILD_APPS)
  # The options of the subcommands and how they become the pipeline's jobs, with the subcommand
  # registry: a library of their own, since the Python module (python/) parses the same options.
  set(RAMENO_CLI_OPTION_FILES command common solve_options export_options marker_cleaning solver_options calibrate_options simulate_options validate_options)
  set(option_srcs "")
  foreach(f ${RAMENO_CLI_OPTION_FILES})
    list(APPEND option_srcs ${PROJECT_SOURCE_DIR}/apps/rameno/${f}.cpp)
  endforeach()
  add_library(rameno_cli_options STATIC ${option_srcs})
  set_target_properties(rameno_cli_options PROPERTIES POSITION_INDEPENDENT_CODE ON
                        UNITY_BUILD ${RAMENO_UNITY} UNITY_BUILD_BATCH_SIZE ${RAMENO_UNITY_BATCH})
  target_include_directories(rameno_cli_options PUBLIC ${PROJECT_SOURCE_DIR}/apps/rameno)
  target_compile_definitions(rameno_cli_options PRIVATE RAMENO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_libraries(rameno_cli_options PUBLIC rameno fmt::fmt PRIVATE rameno_warnings)

  file(GLOB app_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/rameno/*.cpp)
  list(REMOVE_ITEM app_srcs ${option_srcs})
  add_executable(rameno_cli ${app_srcs})
  set_target_properties(rameno_cli PROPERTIES OUTPUT_NAME rameno RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                        UNITY_BUILD ${RAMENO_UNITY} UNITY_BUILD_BATCH_SIZE ${RAMENO_UNITY_BATCH})
  target_compile_definitions(rameno_cli PRIVATE RAMENO_VERSION="${PROJECT_VERSION}"
                             RAMENO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_libraries(rameno_cli PRIVATE rameno_cli_options rameno fmt::fmt nlohmann_json::nlohmann_json TBB::tbb rameno_warnings)
  # Every subcommand file parses CLI11 (header-only, ~6 s of CPU a file) and the pipeline's headers
  # (Eigen); one precompiled header for the CLI halves the compile time of each (measured: 16.8 s ->
  # 8.7 s for solve_options.cpp), which is most of what `make demo` compiles after the library.
  option(RAMENO_CLI_PCH "Precompile CLI11, fmt and Eigen for the command-line tool" ON)
  if(RAMENO_CLI_PCH)
    foreach(tgt rameno_cli rameno_cli_options)
      target_precompile_headers(${tgt} PRIVATE <CLI/CLI.hpp> <fmt/format.h> <Eigen/Dense> <Eigen/Geometry>
                                <filesystem> <optional> <string> <vector>)
    endforeach()
  endif()
  install(TARGETS rameno_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The test suite and the benchmarks need GoogleTest and Google Benchmark, which `make demo` does not
# install (scripts/bootstrap.sh demo): without them the suite is left out and configure says so;
# `make test` installs them and configures again.
if(RAMENO_BUILD_TESTS)
  find_package(GTest QUIET)
  if(GTest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "rameno: GoogleTest not found, the test suite is not built (make test installs it)")
  endif()
endif()

if(RAMENO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The web viewer's page template (npm ci + esbuild; skipped without Node.js), for rameno view.
if(RAMENO_BUILD_APPS)
  add_subdirectory(viewer)
endif()

# The Python module (python/, docs/PYTHON.md), with pybind11 and numpy from Debian: on by default
# when they are there (make test installs them). It is built for the system's python3
# (/usr/bin/python3, whose Debian packages provide numpy and pytest) unless Python3_EXECUTABLE says
# otherwise.
if(RAMENO_BUILD_APPS)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  set(rameno_python_default OFF)
  if(Python3_FOUND AND pybind11_FOUND)
    set(rameno_python_default ON)
  endif()
  option(RAMENO_BUILD_PYTHON "Build the Python module (needs pybind11 and numpy)" ${rameno_python_default})
  if(RAMENO_BUILD_PYTHON)
    if(NOT pybind11_FOUND)
      message(FATAL_ERROR "RAMENO_BUILD_PYTHON needs pybind11 (Debian: python3-pybind11 python3-dev)")
    endif()
    add_subdirectory(python)
  else()
    message(STATUS "rameno: pybind11 or the Python headers not found, the Python module is not built (make test installs them)")
  endif()
endif()

# `make bench-compare`: rameno against Simbody's Assembler (bench/compare, docs/PERFORMANCE.md).
if(RAMENO_BUILD_BENCH_COMPARE)
  add_subdirectory(bench/compare)
endif()
if(RAMENO_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "rameno: Google Benchmark not found, the benchmarks are not built (make bench installs it)")
  endif()
endif()

# --- install and find_package(rameno) ---------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/rameno DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rameno ${RAMENO_MODULE_TARGETS} EXPORT ramenoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rameno)
install(EXPORT ramenoTargets NAMESPACE rameno:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rameno)
configure_package_config_file(cmake/ramenoConfig.cmake.in ${PROJECT_BINARY_DIR}/ramenoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rameno)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ramenoConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ramenoConfig.cmake ${PROJECT_BINARY_DIR}/ramenoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rameno)
