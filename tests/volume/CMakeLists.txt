add_executable(volume_tests SectionTest.cpp VolumeTest.cpp)
target_link_libraries(volume_tests PRIVATE seisview::volume seisview_test_support GTest::gtest_main)
gtest_discover_tests(volume_tests DISCOVERY_TIMEOUT 60)
