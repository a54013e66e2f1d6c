add_executable(workarea_tests
  AmplitudeHistogramTest.cpp
  AmplitudeTallyTest.cpp
  ConverterTest.cpp
  ManifestTest.cpp
  VolumePlacementTest.cpp
  WorkAreaWriterTest.cpp
  WriterFaultsTest.cpp
  ../segy/SegyioReference.cpp
  ../segy/TestSurveys.cpp)
target_include_directories(workarea_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/segy)
target_link_libraries(workarea_tests PRIVATE seisview::workarea seisview::volume
                                             seisview_test_support GTest::gtest_main
                                             nlohmann_json::nlohmann_json)
target_compile_definitions(workarea_tests PRIVATE
  SEGYIO_CUBE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/segyio_cube.py"
  DEBIAN_PYTHON="/usr/bin/python3")
gtest_discover_tests(workarea_tests DISCOVERY_TIMEOUT 60)

if(SEISVIEW_WITH_VTK)
  # The volume file as ParaView reads it: through VTK's own XML reader.
  # GeoreferenceTest: where VTK places every trace of a rotated survey.
  add_executable(workarea_vtk_tests GeoreferenceTest.cpp VtkReaderTest.cpp Version1WorkArea.cpp
                                    ../segy/TestSurveys.cpp)
  target_include_directories(workarea_vtk_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/segy)
  target_link_libraries(workarea_vtk_tests PRIVATE seisview::workarea seisview::volume
                                                   seisview_test_support GTest::gtest_main
                                                   VTK::IOXML VTK::CommonDataModel
                                                   nlohmann_json::nlohmann_json)
  gtest_discover_tests(workarea_vtk_tests DISCOVERY_TIMEOUT 60)
endif()
