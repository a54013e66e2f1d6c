add_executable(render_tests RayCasterTest.cpp ReferenceTest.cpp TransferFunctionTest.cpp)
target_link_libraries(render_tests PRIVATE seisview::render seisview_test_support GTest::gtest_main)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
