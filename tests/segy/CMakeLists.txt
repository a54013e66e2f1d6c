add_executable(segy_tests
  GeometryTest.cpp
  MappedFileFaultTest.cpp
  SegyioReference.cpp
  TestSurveys.cpp
  SampleFormatTest.cpp
  SegyFileTest.cpp
  SegyioReferenceTest.cpp
  SyntheticTest.cpp
  TextHeaderTest.cpp)
target_link_libraries(segy_tests PRIVATE seisview::segy seisview_test_support GTest::gtest_main
                                         nlohmann_json::nlohmann_json)
gtest_discover_tests(segy_tests DISCOVERY_TIMEOUT 60)
