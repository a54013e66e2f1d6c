# workarea: the work area folder, its manifest, the atomic writer and the SEG-Y converter. No VTK,
# no Qt.
add_library(seisview_workarea
  AmplitudeHistogram.cpp
  AmplitudeTally.cpp
  AtomicFile.cpp
  Converter.cpp
  Manifest.cpp
  SurveyMap.cpp
  VolumePlacement.cpp
  Vti.cpp
  WorkArea.cpp
  WorkAreaCheck.cpp
  Workers.cpp
  WorkAreaWriter.cpp)
add_library(seisview::workarea ALIAS seisview_workarea)
target_include_directories(seisview_workarea PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_workarea PUBLIC seisview::segy seisview_options
                                        PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
