add_executable(borehole_tests
  SamplesTest.cpp
  VariogramTest.cpp
  VariogramFitTest.cpp
  KrigingTest.cpp
  GstatReferenceTest.cpp)
target_link_libraries(borehole_tests PRIVATE seisview::borehole seisview_test_support
                                             GTest::gtest_main)
# R's meuse data (sp package) and gstat's answers on it, written by a fixture when Rscript exists;
# the meuse tests skip without them (and fail when CI is set).
find_program(SEISVIEW_RSCRIPT Rscript)
set(BOREHOLE_MEUSE_DIR "${CMAKE_CURRENT_BINARY_DIR}/meuse")
if(SEISVIEW_RSCRIPT)
  add_test(NAME borehole_export_meuse
           COMMAND ${SEISVIEW_RSCRIPT} ${CMAKE_CURRENT_SOURCE_DIR}/export_meuse.R
                   ${BOREHOLE_MEUSE_DIR}/meuse.csv ${BOREHOLE_MEUSE_DIR}/meuse_variogram.csv
                   ${BOREHOLE_MEUSE_DIR}/meuse_fits.csv)
  set_tests_properties(borehole_export_meuse PROPERTIES FIXTURES_SETUP borehole_meuse)
  set(BOREHOLE_HAVE_RSCRIPT 1)
else()
  set(BOREHOLE_HAVE_RSCRIPT 0)
endif()
target_compile_definitions(borehole_tests PRIVATE SEISVIEW_MEUSE_DIR="${BOREHOLE_MEUSE_DIR}"
                                                  SEISVIEW_HAVE_RSCRIPT=${BOREHOLE_HAVE_RSCRIPT})
gtest_discover_tests(borehole_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED borehole_meuse)
