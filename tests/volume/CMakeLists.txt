add_executable(volume_tests ExtractTest.cpp SectionTest.cpp SliceCopyTest.cpp TruncatedVolumeTest.cpp
                            VolumeTest.cpp WorkAreaHistogramTest.cpp)
target_link_libraries(volume_tests PRIVATE seisview::volume seisview::segy seisview_test_support
                                           GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(volume_tests DISCOVERY_TIMEOUT 60)
