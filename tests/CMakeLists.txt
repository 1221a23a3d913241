find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror src/: tests/unit/<module>/test_<file>.cpp.
file(GLOB_RECURSE CF_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(calforge_unit_tests ${CF_UNIT_TESTS} support/test_support.cpp)
target_include_directories(calforge_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(calforge_unit_tests PRIVATE calforge_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(calforge_unit_tests PRIVATE
  CF_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(calforge_unit_tests DISCOVERY_TIMEOUT 60)

# Integration tests run the real calforge binary (and the C compilers).
file(GLOB CF_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/*.cpp)
add_executable(calforge_integration_tests ${CF_INTEGRATION_TESTS} support/test_support.cpp)
target_include_directories(calforge_integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(calforge_integration_tests PRIVATE calforge_lib GTest::gtest GTest::gtest_main)
add_dependencies(calforge_integration_tests calforge)
target_compile_definitions(calforge_integration_tests PRIVATE
  CF_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CF_CALFORGE_EXE="$<TARGET_FILE:calforge>"
  CF_C_COMPILER="${CMAKE_C_COMPILER}" CF_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
gtest_discover_tests(calforge_integration_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "CALFORGE_CALIB_DIR=${CMAKE_SOURCE_DIR}/calib")

# libFuzzer harnesses (clang, built by the test itself).
add_subdirectory(fuzz)

# calforge-rt's C code in the unit tests (tests/unit/rt/).
if(TARGET cf_rt_h5)
  target_link_libraries(calforge_unit_tests PRIVATE cf_rt_h5)
endif()

# calforge-rt (src/rt/) in the integration tests, and the runtime's own checks:
# cppcheck + MISRA add-on, strict host and Cortex-M4F builds, its fuzz harness.
if(TARGET calforge-rt)
  add_dependencies(calforge_integration_tests calforge-rt)
  target_compile_definitions(calforge_integration_tests PRIVATE CF_CALFORGE_RT_EXE="$<TARGET_FILE:calforge-rt>")
endif()
if(TARGET calforge-rt-embedded)
  add_dependencies(calforge_integration_tests calforge-rt-embedded)
  target_compile_definitions(calforge_integration_tests PRIVATE
    CF_CALFORGE_RT_EMBEDDED_EXE="$<TARGET_FILE:calforge-rt-embedded>")
endif()
if(TARGET calforge-rt-embedded-scooter)
  add_dependencies(calforge_integration_tests calforge-rt-embedded-scooter)
  target_compile_definitions(calforge_integration_tests PRIVATE
    CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE="$<TARGET_FILE:calforge-rt-embedded-scooter>")
endif()
add_subdirectory(runtime_checks)

# The module layers of src/ (an upward include must not build).
add_subdirectory(layers)

if(CALFORGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
