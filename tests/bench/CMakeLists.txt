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
