# libFuzzer harnesses, built with clang at test time (the suite itself is
# built with gcc under ASan): the script compiles the harness and the few
# sources it needs, then runs a fixed, seeded number of iterations.
# Skipped (exit 77) when clang or its libFuzzer runtime is not installed.
add_test(NAME fuzz_dcm_reader
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz_dcm.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/dcm 20000)
set_tests_properties(fuzz_dcm_reader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
