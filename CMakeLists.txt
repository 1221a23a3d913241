cmake_minimum_required(VERSION 3.25)
project(calforge VERSION 0.1.0 LANGUAGES C CXX)

# C++20 for the toolchain; C99 for src/runtime/ (the ECU-side library).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CALFORGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CALFORGE_BUILD_BENCH "Build the Google Benchmark programs in tests/bench" ON)
option(CALFORGE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(CALFORGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies: Debian packages only, found the ordinary way ------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)   # SHA-256 for provenance
find_package(Boost 1.74 REQUIRED)                   # Boost.Math (header-only) root finding
find_package(Threads REQUIRED)
find_package(LibXml2 REQUIRED)                      # CDFX reader (export/cdfx_reader)
pkg_check_modules(LIBELF REQUIRED IMPORTED_TARGET libelf)  # calforge a2l update (export/elf_symbols)

# MPI for `calforge study` under mpirun (issue 8): on when OpenMPI is found
# (the Debian packages libopenmpi-dev openmpi-bin); OFF builds without it.
find_package(MPI COMPONENTS C QUIET)
set(_cf_mpi_default OFF)
if(MPI_C_FOUND)
  include(CheckSymbolExists)
  set(CMAKE_REQUIRED_INCLUDES ${MPI_C_INCLUDE_DIRS})
  check_symbol_exists(OMPI_MAJOR_VERSION "mpi.h" CALFORGE_MPI_IS_OPENMPI)
  unset(CMAKE_REQUIRED_INCLUDES)
  if(CALFORGE_MPI_IS_OPENMPI)
    set(_cf_mpi_default ON)
  endif()
endif()
option(CALFORGE_MPI "Spread study cases over MPI ranks under mpirun (OpenMPI)" ${_cf_mpi_default})
if(CALFORGE_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "CALFORGE_MPI=ON but no MPI was found (install libopenmpi-dev openmpi-bin)")
endif()

# ---- version and git commit (provenance) ------------------------------------
set(CALFORGE_GIT_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=12 HEAD
                  WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}"
                  OUTPUT_VARIABLE CALFORGE_GIT_COMMIT
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
configure_file(src/core/version.hpp.in "${CMAKE_BINARY_DIR}/generated/calforge/version.hpp" @ONLY)

# Designated initializers leave fields at their in-class defaults on purpose.
set(CALFORGE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wno-missing-field-initializers)

add_subdirectory(src)

if(CALFORGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
