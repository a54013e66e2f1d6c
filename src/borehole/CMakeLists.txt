# borehole: samples, variograms, neighbour search, kriging, IDW and the gridding loop. No VTK, no Qt.
add_library(seisview_borehole
  Csv.cpp
  Samples.cpp
  Tops.cpp
  Variogram.cpp
  VariogramFit.cpp
  Neighbours.cpp
  Kriging.cpp
  Gridding.cpp)
add_library(seisview::borehole ALIAS seisview_borehole)
target_include_directories(seisview_borehole PUBLIC ${PROJECT_SOURCE_DIR}/include
                                             PRIVATE ${NANOFLANN_INCLUDE_DIR} ${CSV_INCLUDE_DIR}
                                                     ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seisview_borehole PUBLIC seisview::volume seisview::workarea seisview_options
                                        PRIVATE Eigen3::Eigen Threads::Threads
                                                nlohmann_json::nlohmann_json ${CSV_LIBRARY})
