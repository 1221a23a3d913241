# calforge-rt: the lightweight runtime simulator, plain C99 over the runtime
# library (src/runtime/). Kept out of the calforge_lib glob: it links nothing
# but the runtime, libc, libm and (the file-reading build) the HDF5 C library.
set(CF_RT_STRICT -Wall -Wextra -Werror -pedantic)

# The simulation core: plant, simulation, cycle reader, reports. No HDF5.
add_library(cf_rt_core STATIC rt_plant.c rt_sim.c rt_scooter_sim.c rt_cycle.c rt_report.c)
target_include_directories(cf_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(cf_rt_core PRIVATE ${CF_RT_STRICT})
set_target_properties(cf_rt_core PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_rt_core PUBLIC cf_runtime m)

# The table-file loader (HDF5 C library + its high-level dimension scales).
add_library(cf_rt_h5 STATIC rt_h5.c rt_h5_scooter.c)
target_include_directories(cf_rt_h5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cf_rt_h5 PRIVATE ${HDF5_DEFINITIONS})
target_compile_options(cf_rt_h5 PRIVATE ${CF_RT_STRICT})
set_target_properties(cf_rt_h5 PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_rt_h5 PUBLIC cf_rt_core ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})

add_executable(calforge-rt rt_main.c)
target_compile_options(calforge-rt PRIVATE ${CF_RT_STRICT})
set_target_properties(calforge-rt PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(calforge-rt PRIVATE cf_rt_h5)

# The embedded build: the emitted headers of one table set compiled in
# (tables/<set>.h for the ECU table, tables/<set>_plant.h for the plant), no
# HDF5 and no file. CALFORGE_RT_EMBED_SET names the set (empty: not built).
set(CALFORGE_RT_EMBED_SET "ev_thesis" CACHE STRING "table set compiled into calforge-rt-embedded (empty: none)")
set(_embed_dir ${CMAKE_SOURCE_DIR}/tables)
if(CALFORGE_RT_EMBED_SET AND EXISTS ${_embed_dir}/${CALFORGE_RT_EMBED_SET}.h
   AND EXISTS ${_embed_dir}/${CALFORGE_RT_EMBED_SET}_plant.h)
  string(TOUPPER ${CALFORGE_RT_EMBED_SET} _embed_uc)
  add_executable(calforge-rt-embedded rt_main.c rt_embedded.c)
  target_include_directories(calforge-rt-embedded PRIVATE ${_embed_dir})
  target_compile_definitions(calforge-rt-embedded PRIVATE CF_RT_SET=${CALFORGE_RT_EMBED_SET}
                             CF_RT_SET_UC=${_embed_uc} CF_RT_TABLES_HEADER="${CALFORGE_RT_EMBED_SET}.h"
                             CF_RT_PLANT_HEADER="${CALFORGE_RT_EMBED_SET}_plant.h")
  target_compile_options(calforge-rt-embedded PRIVATE ${CF_RT_STRICT})
  set_target_properties(calforge-rt-embedded PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
  target_link_libraries(calforge-rt-embedded PRIVATE cf_rt_core)
endif()
