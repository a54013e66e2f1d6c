# segy: memory-mapped SEG-Y reading, geometry, writing. Standard library only.
add_library(seisview_segy
  Error.cpp
  EscapedText.cpp
  Geometry.cpp
  HeaderFields.cpp
  MappedFile.cpp
  SampleFormat.cpp
  SegyFile.cpp
  Synthetic.cpp
  TextHeader.cpp
  Writer.cpp)
add_library(seisview::segy ALIAS seisview_segy)
target_include_directories(seisview_segy PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_segy PUBLIC seisview_options)
