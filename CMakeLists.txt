cmake_minimum_required(VERSION 3.25)
project(boomsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BOOMSPH_WERROR "Treat warnings as errors" ON)
option(BOOMSPH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BOOMSPH_BENCH "Build Google Benchmark micro-benchmarks" ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(OpenMP REQUIRED)
find_package(hwy REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

set(BOOMSPH_WARN -Wall -Wextra -Wpedantic)
if(BOOMSPH_WERROR)
  list(APPEND BOOMSPH_WARN -Werror)
endif()
if(BOOMSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # the pair passes for one instruction set only (the compiler's baseline): instrumented, the
  # Highway templates for every set take the compiler over a quarter of an hour
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/pair_passes.cpp PROPERTIES COMPILE_DEFINITIONS HWY_COMPILE_ONLY_STATIC=1)
endif()

# The layers, each a library (docs/architecture.md): core (the SPH solver; OpenMP and Highway,
# no I/O library), flume (walls, flap, boom, inlet, absorber, oil accounting), io (case files, snapshots,
# checkpoints), post (pictures, reports, sweeps), and the command in app/. Headers sit beside
# their sources and are included as "layer/name.hpp".
function(boomsph_layer name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(boomsph_${name} STATIC ${srcs})
  target_include_directories(boomsph_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(boomsph_${name} PRIVATE ${BOOMSPH_WARN})
endfunction()

boomsph_layer(core)
# Google Highway: the pair geometry is compiled for several instruction sets, chosen at run time
target_link_libraries(boomsph_core PUBLIC OpenMP::OpenMP_CXX PRIVATE hwy::hwy)

boomsph_layer(flume)
target_link_libraries(boomsph_flume PUBLIC boomsph_core PRIVATE fmt::fmt)

boomsph_layer(io)
target_link_libraries(boomsph_io PUBLIC boomsph_flume fmt::fmt nlohmann_json::nlohmann_json PRIVATE PkgConfig::TOMLPP)

boomsph_layer(post)
target_link_libraries(boomsph_post PUBLIC boomsph_io fmt::fmt nlohmann_json::nlohmann_json PkgConfig::CAIRO)
target_compile_definitions(boomsph_post PRIVATE BOOMSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB BOOMSPH_APP CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
add_executable(boomsph ${BOOMSPH_APP})
target_compile_options(boomsph PRIVATE ${BOOMSPH_WARN})
target_compile_definitions(boomsph PRIVATE BOOMSPH_VERSION="${PROJECT_VERSION}" BOOMSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(boomsph PRIVATE boomsph_post CLI11::CLI11)

# MPI (optional): `mpirun -np K boomsph sweep ...` shares a sweep's runs among the ranks.
option(BOOMSPH_MPI "Build MPI support for sweeps when MPI is found" ON)
set(BOOMSPH_HAVE_MPI 0)
if(BOOMSPH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    target_link_libraries(boomsph PRIVATE MPI::MPI_CXX)
    target_compile_definitions(boomsph PRIVATE BOOMSPH_MPI=1)
    set(BOOMSPH_HAVE_MPI 1)
    message(STATUS "boomsph: MPI sweeps enabled (${MPI_CXX_LIBRARY_VERSION_STRING})")
  else()
    message(STATUS "boomsph: MPI not found; sweeps run on one machine only")
  endif()
endif()

enable_testing()
include(tests/docs.cmake)
find_package(GTest REQUIRED)
# The core's own tests link the core alone: it builds and is tested without any I/O library.
file(GLOB BOOMSPH_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/core/test_*.cpp)
add_executable(boomsph_core_tests ${BOOMSPH_CORE_TESTS})
target_compile_options(boomsph_core_tests PRIVATE ${BOOMSPH_WARN})
target_link_libraries(boomsph_core_tests PRIVATE boomsph_core GTest::gtest GTest::gtest_main)
include(GoogleTest)

# Every GoogleTest test becomes a ctest test. Two kinds are taken out of discovery and added one
# by one (docs/validation.md lists both with their current numbers):
# - KNOWN_FAILURES run as expected failures (WILL_FAIL, label known_failure): a fix makes the
#   test "fail", so the change shows and must be acknowledged by moving the name out of the list;
# - LONG (label long) are left out of CI and run by `ctest --preset long`.
function(boomsph_add_gtests target)
  cmake_parse_arguments(A "" "TIMEOUT;LONG_TIMEOUT" "LABELS;KNOWN_FAILURES;LONG" ${ARGN})
  set(out ${A_KNOWN_FAILURES} ${A_LONG})
  set(filter "")
  if(out)
    list(JOIN out ":" joined)
    set(filter TEST_FILTER "-${joined}")
  endif()
  set(labels "")
  if(A_LABELS)
    set(labels LABELS ${A_LABELS})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 ${filter} PROPERTIES TIMEOUT ${A_TIMEOUT} ${labels})
  foreach(t ${A_KNOWN_FAILURES})
    add_test(NAME ${t} COMMAND ${target} --gtest_filter=${t})
    set_tests_properties(${t} PROPERTIES WILL_FAIL TRUE TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS};known_failure")
  endforeach()
  foreach(t ${A_LONG})
    add_test(NAME ${t} COMMAND ${target} --gtest_filter=${t})
    set_tests_properties(${t} PROPERTIES TIMEOUT ${A_LONG_TIMEOUT} LABELS "${A_LABELS};long")
  endforeach()
endfunction()

boomsph_add_gtests(boomsph_core_tests TIMEOUT 900
  KNOWN_FAILURES
    Passes.FreeSurfaceRuleFlagsASqueezedTopRow)  # a top row at 0.78 dx has a kernel sum above beta

file(GLOB BOOMSPH_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.cpp)
add_executable(boomsph_tests ${BOOMSPH_TESTS})
target_compile_options(boomsph_tests PRIVATE ${BOOMSPH_WARN})
target_link_libraries(boomsph_tests PRIVATE boomsph_post GTest::gtest GTest::gtest_main)
target_compile_definitions(boomsph_tests PRIVATE BOOMSPH_EXE="$<TARGET_FILE:boomsph>"
  BOOMSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(boomsph_tests boomsph)
boomsph_add_gtests(boomsph_tests TIMEOUT 900)

# Validation against theory and experiment: whole runs of cases/validation at CI resolution.
# Labelled "slow": the sanitizer preset leaves them out.
file(GLOB BOOMSPH_VALIDATION CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/validation_*.cpp)
# Not built with the sanitizers: their CI run leaves the slow label out anyway.
if(BOOMSPH_VALIDATION AND NOT BOOMSPH_SANITIZE)
  add_executable(boomsph_validation ${BOOMSPH_VALIDATION})
  target_compile_options(boomsph_validation PRIVATE ${BOOMSPH_WARN})
  target_link_libraries(boomsph_validation PRIVATE boomsph_post GTest::gtest GTest::gtest_main)
  target_compile_definitions(boomsph_validation PRIVATE BOOMSPH_EXE="$<TARGET_FILE:boomsph>"
    BOOMSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BOOMSPH_HAVE_MPI=${BOOMSPH_HAVE_MPI})
  add_dependencies(boomsph_validation boomsph)
  boomsph_add_gtests(boomsph_validation TIMEOUT 1200 LONG_TIMEOUT 3600 LABELS slow
    KNOWN_FAILURES
      Validation.AbsorberReflectionPaperLayer     # the paper's layer reflects Kr = 0.3-0.47
      Validation.SubmergedHeavyOilBlobRisesCoarse  # dx = 0.094: the heavy-oil blob sinks 0.8 m in 4 s
      Current.SurfaceInFrontOfAHeldBoomRunsAtTheMean  # the surface in front of the boom stalls: 0.37 m/s against 0.5
    LONG
      Validation.AbsorberReflectionPeriod2p5s     # passes; 200 s of CPU
      Validation.HeavyOilPouredAsASlickFloatsFine  # dx = 0.047: about 2.5 minutes on one core
      Validation.SubmergedHeavyOilBlobRises        # dx = 0.047: about 35 s on one core; passes
      Validation.TowedBoomForcesConvergeVertical  # about 9 minutes on two cores each
      Validation.TowedBoomForcesConvergeForwardRaked
      Validation.TowedBoomForcesConvergeTrailing
      Validation.SlickSpreadsAtTheLockReleaseSpeed   # dx = 0.005: 10 minutes on two cores
      Validation.ArrestedFrontHasBenjaminsThickness  # dx = 0.01: 19 minutes on two cores; fails
      Validation.DrainageOnsetAtTheDraftsFroudeNumber  # dx = 0.02: 13 minutes on one core; fails
      Validation.DrainageOnsetAtTheDraftsFroudeNumberHeavierOilLiteralModel # passes; 6 minutes on two cores
      Validation.WaveThroughAFineBoxKeepsItsHeight  # fails: the refined run goes unstable at 7 s; 3 minutes on one core
      Refine.HydrostaticTankWithAFineBoxFiveSecondsNoDrift)  # fails the drift bound (9 mm; the uniform tank 5 mm); 8 minutes on one core
endif()

if(BOOMSPH_BENCH AND NOT BOOMSPH_SANITIZE)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB BOOMSPH_BENCHES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/bench_*.cpp)
    if(BOOMSPH_BENCHES)
      add_executable(boomsph_bench ${BOOMSPH_BENCHES})
      target_compile_options(boomsph_bench PRIVATE ${BOOMSPH_WARN})
      target_link_libraries(boomsph_bench PRIVATE boomsph_io hwy::hwy benchmark::benchmark benchmark::benchmark_main)
      target_compile_definitions(boomsph_bench PRIVATE BOOMSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    endif()
  endif()
endif()
