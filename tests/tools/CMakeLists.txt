add_executable(tools_tests SeisCliTest.cpp WorkAreaCliTest.cpp KrigeCliTest.cpp WellsCliTest.cpp
                           ExportCliTest.cpp FaultsCliTest.cpp DamagedWorkAreaCliTest.cpp
                           PrepareCliTest.cpp
                           SeisProcess.cpp ../segy/TestSurveys.cpp
                           ../workarea/Version1WorkArea.cpp)
target_include_directories(tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/segy
                                               ${PROJECT_SOURCE_DIR}/tests/workarea)
if(SEISVIEW_WITH_VTK AND SEISVIEW_HAVE_OFFSCREEN)
  target_sources(tools_tests PRIVATE RenderCliTest.cpp)
  target_compile_definitions(tools_tests PRIVATE SEIS_HAS_RENDER=1)
  target_link_libraries(tools_tests PRIVATE PNG::PNG)  # seis render's pixels, read back
endif()
target_link_libraries(tools_tests PRIVATE seisview_tools seisview_test_support
                                          seisview_postgres_test_server
                                          GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
target_compile_definitions(tools_tests PRIVATE SEIS_EXECUTABLE="$<TARGET_FILE:seis>"
  SEGYIO_READ_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/segyio_read.py"
  DEBIAN_PYTHON="/usr/bin/python3")
add_dependencies(tools_tests seis)
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "LSAN_OPTIONS=${SEISVIEW_OSMESA_LSAN_OPTIONS}")
