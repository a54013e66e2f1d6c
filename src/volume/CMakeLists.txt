# volume: in-memory and memory-mapped volumes, work areas opened for viewing, sections, and
# extraction (sub-volumes and random lines out as SEG-Y, .vti or work areas). No VTK, no Qt.
add_library(seisview_volume
  Extract.cpp
  Section.cpp
  SliceCopy.cpp
  Volume.cpp
  WorkAreaHistogram.cpp
  WorkAreaVolume.cpp)
add_library(seisview::volume ALIAS seisview_volume)
target_include_directories(seisview_volume PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_volume PUBLIC seisview::workarea seisview::segy seisview_options
                                      PRIVATE nlohmann_json::nlohmann_json)
