# Google Benchmark programs (run them from a Release build; see README).
find_package(benchmark REQUIRED)
file(GLOB CF_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
foreach(src IN LISTS CF_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE calforge_lib benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE CF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Smoke run (one short repetition, no timing asserted) so benchmarks do not rot.
  add_test(NAME bench_smoke.${name} COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench-smoke ENVIRONMENT CF_BENCH_SMOKE=1)
endforeach()

# The runtime benchmark also drives calforge-rt's simulation core and loader (src/rt/).
if(TARGET bench_runtime AND TARGET cf_rt_h5)
  target_link_libraries(bench_runtime PRIVATE cf_rt_h5)
endif()

# The runtime as an ECU compiles it (cf_real = float: runtime/cf_real.h), for
# the lookups as an ECU runs them (ecu/bench_runtime_ecu.cpp, over the flashed
# table tables/ev_thesis.h). Its own library and program: everything else
# links the simulators' double build (cf_runtime, CF_REAL_DOUBLE).
file(GLOB CF_RUNTIME_ECU_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/runtime/*.c)
add_library(cf_runtime_ecu STATIC ${CF_RUNTIME_ECU_SOURCES})
target_include_directories(cf_runtime_ecu PUBLIC ${CMAKE_SOURCE_DIR}/src/runtime)
set_target_properties(cf_runtime_ecu PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(cf_runtime_ecu PUBLIC m)
add_executable(bench_runtime_ecu ecu/bench_runtime_ecu.cpp)
target_include_directories(bench_runtime_ecu PRIVATE ${CMAKE_SOURCE_DIR}/tables ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_runtime_ecu PRIVATE cf_runtime_ecu benchmark::benchmark benchmark::benchmark_main)
add_test(NAME bench_smoke.bench_runtime_ecu COMMAND bench_runtime_ecu --benchmark_min_time=0.01)
set_tests_properties(bench_smoke.bench_runtime_ecu PROPERTIES LABELS bench-smoke ENVIRONMENT CF_BENCH_SMOKE=1)
