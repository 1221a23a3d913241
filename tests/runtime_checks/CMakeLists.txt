# Checks of the C99 runtime (src/runtime/) that need tools rather than a test
# binary. Each is a shell script that exits 77 (ctest: skipped, with a message)
# when its tool is not installed.
set(_rt_src ${CMAKE_SOURCE_DIR}/src/runtime)

# cppcheck over src/runtime/: no findings allowed.
add_test(NAME runtime_cppcheck COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_cppcheck.sh ${CMAKE_SOURCE_DIR} strict)
# The MISRA C:2012 add-on over the runtime and every emitted header: fails on a
# finding that misra_deviations.txt does not list.
add_test(NAME runtime_misra_report
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_cppcheck.sh ${CMAKE_SOURCE_DIR} misra ${CMAKE_CURRENT_BINARY_DIR}/misra)

# Strict C99 builds of the runtime with an emitted header (tables/ev_thesis.h):
# gcc and clang on the host (compiled, linked and run), arm-none-eabi-gcc for a
# Cortex-M4F (compiled, sizes reported).
foreach(mode gcc clang cortex-m4f)
  add_test(NAME runtime_build_${mode}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_runtime_build.sh ${CMAKE_SOURCE_DIR} ${mode}
                   ${CMAKE_CURRENT_BINARY_DIR}/build_${mode})
endforeach()

# libFuzzer over table binding and lookup (clang), a fixed seeded number of runs.
add_test(NAME fuzz_runtime_tables
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzz_runtime.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/fuzz_runtime 200000)
set_tests_properties(runtime_cppcheck runtime_misra_report runtime_build_gcc runtime_build_clang
                     runtime_build_cortex-m4f fuzz_runtime_tables PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The add-on over every emitted header takes minutes on a loaded machine.
set_tests_properties(runtime_misra_report PROPERTIES TIMEOUT 1800)
