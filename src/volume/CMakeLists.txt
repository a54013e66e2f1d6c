# volume: in-memory and memory-mapped volumes, and work areas opened for viewing. No VTK, no Qt.
add_library(seisview_volume
  Section.cpp
  Volume.cpp
  WorkAreaVolume.cpp)
add_library(seisview::volume ALIAS seisview_volume)
target_include_directories(seisview_volume PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_volume PUBLIC seisview::workarea seisview_options)
