# Folder = module. Each folder's sources are globbed (CONFIGURE_DEPENDS re-runs
# the glob on every build), so adding a file to a module needs no CMake edit.

# ---- C99 runtime: the ECU-side logic, no C++ ---------------------------------
file(GLOB CF_RUNTIME_SOURCES CONFIGURE_DEPENDS runtime/*.c)
add_library(cf_runtime STATIC ${CF_RUNTIME_SOURCES})
target_include_directories(cf_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runtime)
target_compile_options(cf_runtime PRIVATE -Wall -Wextra -Werror -pedantic)
set_target_properties(cf_runtime PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_runtime PUBLIC m)

# ---- the C++ toolchain library -----------------------------------------------
set(CF_MODULES core components models regen ev ems export study)
set(CF_LIB_SOURCES "")
foreach(m IN LISTS CF_MODULES)
  file(GLOB _s CONFIGURE_DEPENDS ${m}/*.cpp)
  list(APPEND CF_LIB_SOURCES ${_s})
endforeach()
# The runtime files a generated C header needs, embedded in calforge so that
# every C export writes them beside the header (export/c_runtime_files.hpp).
set(CF_EMITTED_RUNTIME cf_lut.h cf_lut.c)
set(_cf_rt_inc ${CMAKE_BINARY_DIR}/generated/export/c_runtime_files.inc)
list(TRANSFORM CF_EMITTED_RUNTIME PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/ OUTPUT_VARIABLE _cf_rt_deps)
string(REPLACE ";" "," _cf_rt_files "${CF_EMITTED_RUNTIME}")
add_custom_command(OUTPUT ${_cf_rt_inc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_cf_rt_inc} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/runtime
          -DFILES=${_cf_rt_files} -P ${CMAKE_CURRENT_SOURCE_DIR}/export/embed_runtime.cmake
  DEPENDS ${_cf_rt_deps} ${CMAKE_CURRENT_SOURCE_DIR}/export/embed_runtime.cmake
  COMMENT "Embedding the emitted runtime sources" VERBATIM)
list(APPEND CF_LIB_SOURCES ${_cf_rt_inc})
add_library(calforge_lib STATIC ${CF_LIB_SOURCES})
target_include_directories(calforge_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_compile_definitions(calforge_lib PUBLIC ${HDF5_DEFINITIONS})
target_compile_options(calforge_lib PRIVATE ${CALFORGE_WARNINGS})
target_link_libraries(calforge_lib PUBLIC
  cf_runtime Eigen3::Eigen NLopt::nlopt PkgConfig::IPOPT
  ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES}
  tomlplusplus::tomlplusplus CLI11::CLI11 nlohmann_json::nlohmann_json
  OpenSSL::Crypto Boost::headers Threads::Threads LibXml2::LibXml2 PkgConfig::LIBELF)
if(CALFORGE_MPI)  # study/study_mpi.cpp: the only file that includes <mpi.h>
  target_link_libraries(calforge_lib PUBLIC MPI::MPI_C)
  target_compile_definitions(calforge_lib PUBLIC CALFORGE_HAVE_MPI=1)
endif()

# ---- the calforge program ------------------------------------------------------
file(GLOB CF_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(calforge ${CF_CLI_SOURCES})
target_compile_options(calforge PRIVATE ${CALFORGE_WARNINGS})
target_link_libraries(calforge PRIVATE calforge_lib)

# ---- calforge-rt: the runtime simulator (C99, outside the calforge_lib glob) ----
add_subdirectory(rt)
