# Every input under regressions/TARGET (crashes the fuzzers found, fixed) and every committed seed
# under fuzz/seeds/TARGET, run through the target's entry (fuzz/FuzzEntries.h).
add_executable(fuzz_regression_tests FuzzRegressionTest.cpp)
target_link_libraries(fuzz_regression_tests PRIVATE seisview_fuzz_entries GTest::gtest_main)
target_compile_definitions(fuzz_regression_tests PRIVATE
  SEISVIEW_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/regressions"
  SEISVIEW_FUZZ_SEEDS="${PROJECT_SOURCE_DIR}/fuzz/seeds")
gtest_discover_tests(fuzz_regression_tests DISCOVERY_TIMEOUT 60)
