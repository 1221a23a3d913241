# calforge-rt: the lightweight runtime simulator, plain C99 over the runtime
# library (src/runtime/). Kept out of the calforge_lib glob: it links nothing
# but the runtime, the plant kernels, calforge's C readers (src/formats/),
# the runtime's model of a table set (src/rt_model/),
# libc, libm and (the file-reading build) the HDF5 C library and libcrypto.
set(CF_RT_STRICT -Wall -Wextra -Werror -pedantic)

# The simulation core: simulation, cycle reader, reports, over the model
# from a table set (src/rt_model: the loader, shared with calforge validate).
# No HDF5.
add_library(cf_rt_core STATIC rt_sim.c rt_scooter_sim.c rt_cycle.c rt_report.c)
target_include_directories(cf_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(cf_rt_core PRIVATE ${CF_RT_STRICT})
set_target_properties(cf_rt_core PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_rt_core PUBLIC cf_rt_model cf_plant cf_runtime cf_formats m)

# The table-file loader: the file read by calforge's own reader
# (formats/h5: the HDF5 C library, libcrypto's SHA-256 for the content hash).
add_library(cf_rt_h5 STATIC rt_h5.c)
target_include_directories(cf_rt_h5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(cf_rt_h5 PRIVATE ${CF_RT_STRICT})
set_target_properties(cf_rt_h5 PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_rt_h5 PUBLIC cf_rt_core cf_formats_h5)

add_executable(calforge-rt rt_main.c)
target_compile_options(calforge-rt PRIVATE ${CF_RT_STRICT})
set_target_properties(calforge-rt PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(calforge-rt PRIVATE cf_rt_h5)

# The embedded builds: the emitted headers of one table set compiled in
# (tables/<set>.h for the ECU's tables, tables/<set>_plant.h for the plant),
# no HDF5 and no file. CALFORGE_RT_EMBED_SET names an EV's set,
# CALFORGE_RT_EMBED_SCOOTER_SET a scooter's (<name>_fuzzy); empty: not built.
set(CALFORGE_RT_EMBED_SET "ev_thesis" CACHE STRING "EV table set compiled into calforge-rt-embedded (empty: none)")
set(CALFORGE_RT_EMBED_SCOOTER_SET "scooter_rex_fuzzy" CACHE STRING
    "scooter table set compiled into calforge-rt-embedded-scooter (empty: none)")
set(_embed_dir ${CMAKE_SOURCE_DIR}/tables)
function(cf_rt_embedded target set)
  if(set AND EXISTS ${_embed_dir}/${set}.h AND EXISTS ${_embed_dir}/${set}_plant.h)
    string(TOUPPER ${set} _uc)
    add_executable(${target} rt_main.c rt_embedded.c)
    target_include_directories(${target} PRIVATE ${_embed_dir})
    target_compile_definitions(${target} PRIVATE CF_RT_SET=${set} CF_RT_SET_UC=${_uc}
                               CF_RT_TABLES_HEADER="${set}.h" CF_RT_PLANT_HEADER="${set}_plant.h" ${ARGN})
    target_compile_options(${target} PRIVATE ${CF_RT_STRICT})
    set_target_properties(${target} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
    target_link_libraries(${target} PRIVATE cf_rt_core)
  endif()
endfunction()
cf_rt_embedded(calforge-rt-embedded "${CALFORGE_RT_EMBED_SET}")
cf_rt_embedded(calforge-rt-embedded-scooter "${CALFORGE_RT_EMBED_SCOOTER_SET}" CF_RT_SCOOTER)
