cmake_minimum_required(VERSION 3.25)
project(neatpilot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NEATPILOT_WERROR "Treat compiler warnings as errors" ON)
option(NEATPILOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NEATPILOT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(NEATPILOT_TESTS "Build the GoogleTest suites" ON)

if(NEATPILOT_SANITIZE)
  # -g1: line tables are all the sanitizers' stack traces need; full debug info made a file of
  # the sanitizer build take 39 s instead of 28. The preset builds it at -O1, as AddressSanitizer
  # advises: that file took 22 s instead of 33 at -O2
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# warnings live on an interface target so every module opts in the same way
add_library(np_warnings INTERFACE)
target_compile_options(np_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict hits inside libstdc++'s string concatenation at -O3 (GCC PR 105329)
target_compile_options(np_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(NEATPILOT_WERROR)
  target_compile_options(np_warnings INTERFACE -Werror)
endif()

# The many-file targets (the command line, the test binaries) compile in batches of a few
# sources, one translation unit each: the headers they share (JSON, GoogleTest, program
# options, spdlog) are parsed and their templates compiled once a batch rather than once a file.
# A batch's files share one anonymous namespace, so their file-local names must differ.
option(NEATPILOT_BATCH "Compile the many-file targets in batches (unity builds)" ON)
function(np_batch_sources target)
  if(NEATPILOT_BATCH)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
  endif()
endfunction()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of exported sources
# training over MPI processes (train --mpi): on where Open MPI is installed
find_package(MPI COMPONENTS CXX QUIET)
option(NEATPILOT_MPI "Build the MPI evaluation backend" ${MPI_CXX_FOUND})
if(NEATPILOT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "NEATPILOT_MPI is on but no MPI was found (install libopenmpi-dev)")
endif()

add_subdirectory(msp)
add_subdirectory(sim)
add_subdirectory(hil)
add_subdirectory(host)
add_subdirectory(firmware_export)

if(NEATPILOT_TESTS OR NEATPILOT_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
