# Folder = module = one CMake target. Each folder's sources are globbed
# (CONFIGURE_DEPENDS re-runs the glob on every build), so adding a file to a
# module needs no CMake edit.
#
# The layers (docs/design.md) are enforced by the build: a module sees only
# its own headers and those of the modules it links. Every module's headers
# are reached as "<module>/<file>.hpp" through a per-module include root in
# the build tree (build/.../module_include/<module>/<module> -> src/<module>),
# and a target's include path holds only its own root and, transitively, those
# of the modules it links. An upward include (models including ev/..., regen
# including export/...) therefore fails to compile: "No such file".

# cf_c99_library(<folder>): the static library cf_<folder> from src/<folder>/*.c,
# strict C99, its headers reached by their plain names ("cf_lut.h").
function(cf_c99_library folder)
  file(GLOB _s CONFIGURE_DEPENDS ${folder}/*.c)
  add_library(cf_${folder} STATIC ${_s})
  target_include_directories(cf_${folder} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
  target_compile_options(cf_${folder} PRIVATE -Wall -Wextra -Werror -pedantic)
  set_target_properties(cf_${folder} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
  target_link_libraries(cf_${folder} PUBLIC m)
endfunction()

# ---- C99 runtime: the ECU-side logic, no C++ ---------------------------------
cf_c99_library(runtime)
# The simulators' build (runtime/cf_real.h): calforge and calforge-rt compute
# in double. An ECU compiles the same sources without it (float); the checks
# under tests/runtime_checks and tests/fuzz build that float runtime.
target_compile_definitions(cf_runtime PUBLIC CF_REAL_DOUBLE)

# ---- plant kernels: C99 static inline headers, the one home of each equation --
# (src/plant/README.md). Header only; the C++ models and calforge-rt include
# them as "plant_<name>.h".
add_library(cf_plant INTERFACE)
target_include_directories(cf_plant INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/plant)
target_link_libraries(cf_plant INTERFACE cf_runtime m)  # plant_ev.h holds the runtime's blend params

# ---- formats: calforge's own file formats in C99, read once for calforge and
# calforge-rt (src/formats/README.md). Below core, over the plant kernels.
cf_c99_library(formats)
target_link_libraries(cf_formats PUBLIC cf_plant)  # the grade's conversion (plant_road.h)
# formats/h5: the table file's reader, over the HDF5 C library and libcrypto;
# its own target so that calforge-rt's embedded build (no HDF5) links cf_formats alone.
add_library(cf_formats_h5 STATIC formats/h5/table_set_h5.c)
target_include_directories(cf_formats_h5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/formats/h5 PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cf_formats_h5 PRIVATE ${HDF5_DEFINITIONS})
target_compile_options(cf_formats_h5 PRIVATE -Wall -Wextra -Werror -pedantic)
set_target_properties(cf_formats_h5 PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_formats_h5 PUBLIC cf_formats ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES} OpenSSL::Crypto)

# ---- rt_model: the model a table set gives the runtime (C99), loaded and
# checked as calforge-rt takes it; calforge validate runs the same loader on a
# table file (src/rt_model/README.md). Over the runtime, the plant kernels
# and the table-set format; no HDF5 (the embedded build links it alone).
cf_c99_library(rt_model)
target_link_libraries(cf_rt_model PUBLIC cf_plant cf_runtime cf_formats)

# ---- the C++ toolchain: one static library per module ------------------------
set(CF_MODULE_INCLUDE_ROOT ${CMAKE_BINARY_DIR}/module_include)

# cf_module(<name> DEPS <module targets and libraries>...): the library
# cf_<name> from src/<name>/*.cpp, with src/<name>/ reachable as "<name>/..."
# for itself and for the modules that link it, and nothing else of src/.
function(cf_module name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "DEPS")
  set(root ${CF_MODULE_INCLUDE_ROOT}/${name})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${name})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${root}/${name} SYMBOLIC)
  endif()
  file(GLOB _s CONFIGURE_DEPENDS ${name}/*.cpp)
  add_library(cf_${name} STATIC ${_s})
  target_include_directories(cf_${name} PUBLIC ${root})
  target_compile_options(cf_${name} PRIVATE ${CALFORGE_WARNINGS})
  target_link_libraries(cf_${name} PUBLIC ${ARG_DEPS})
endfunction()

# core: lookups, units, errors, config reader, cycles, TableSet, HDF5 io,
# provenance, progress, the RAII NLopt problem. The generated version header
# and HDF5 are its own.
cf_module(core DEPS cf_plant cf_runtime cf_formats cf_formats_h5 ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES}
          tomlplusplus::tomlplusplus OpenSSL::Crypto Threads::Threads NLopt::nlopt)
target_include_directories(cf_core PUBLIC ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cf_core PUBLIC ${HDF5_DEFINITIONS})

cf_module(components DEPS cf_core)
cf_module(models DEPS cf_components cf_core)
cf_module(regen DEPS cf_models Eigen3::Eigen NLopt::nlopt PkgConfig::IPOPT Boost::headers)
cf_module(ev DEPS cf_regen cf_models nlohmann_json::nlohmann_json)
cf_module(ems DEPS cf_models NLopt::nlopt nlohmann_json::nlohmann_json)
cf_module(export DEPS cf_core LibXml2::LibXml2 PkgConfig::LIBELF)
# The runtime files a generated C header needs, embedded in calforge so that
# every C export writes them beside the header (export/c_runtime_files.hpp).
set(CF_EMITTED_RUNTIME cf_real.h cf_lut.h cf_lut.c)
set(_cf_rt_inc ${CMAKE_BINARY_DIR}/generated/export/c_runtime_files.inc)
list(TRANSFORM CF_EMITTED_RUNTIME PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/ OUTPUT_VARIABLE _cf_rt_deps)
string(REPLACE ";" "," _cf_rt_files "${CF_EMITTED_RUNTIME}")
add_custom_command(OUTPUT ${_cf_rt_inc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_cf_rt_inc} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/runtime
          -DFILES=${_cf_rt_files} -P ${CMAKE_CURRENT_SOURCE_DIR}/export/embed_runtime.cmake
  DEPENDS ${_cf_rt_deps} ${CMAKE_CURRENT_SOURCE_DIR}/export/embed_runtime.cmake
  COMMENT "Embedding the emitted runtime sources" VERBATIM)
target_sources(cf_export PRIVATE ${_cf_rt_inc})
# pipeline: config -> tables -> files for each product (regen, scooter),
# shared by the CLI and the study runner.
cf_module(pipeline DEPS cf_ev cf_ems cf_export)
cf_module(study DEPS cf_pipeline nlohmann_json::nlohmann_json)
if(CALFORGE_MPI)  # study/study_mpi.cpp: the only file that includes <mpi.h>
  target_link_libraries(cf_study PUBLIC MPI::MPI_C)
  target_compile_definitions(cf_study PUBLIC CALFORGE_HAVE_MPI=1)
endif()

# Everything at once, for the tests and benchmarks (which may reach any module).
add_library(calforge_lib INTERFACE)
target_link_libraries(calforge_lib INTERFACE cf_study cf_pipeline cf_export cf_ems cf_ev cf_regen
                      cf_models cf_components cf_core CLI11::CLI11)

# ---- the calforge program ------------------------------------------------------
file(GLOB CF_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(calforge ${CF_CLI_SOURCES})
target_include_directories(calforge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(calforge PRIVATE ${CALFORGE_WARNINGS})
target_link_libraries(calforge PRIVATE calforge_lib cf_rt_model)  # validate: the runtime's loader

# ---- calforge-rt: the runtime simulator (C99) -----------------------------------
add_subdirectory(rt)
