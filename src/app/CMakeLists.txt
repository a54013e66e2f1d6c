# app: the Qt workstation. The widgets live in a library so that the QtTest tests drive the same
# code as the `seisview` executable; main() only sets up the OpenGL format and the application.
# It draws through GLX under Qt and never links the OSMesa stand-ins (DESIGN.md, "Offscreen
# rendering").
set(app_headers
  ${PROJECT_SOURCE_DIR}/include/seisview/app/ConvertJob.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/CreateWorkAreaDialog.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/ErrorMessage.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/HeadersPanel.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/MainWindow.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/WorkAreaPanel.h)
add_library(seisview_app
  ${app_headers}
  ConvertJob.cpp
  CreateWorkAreaDialog.cpp
  ErrorMessage.cpp
  HeadersPanel.cpp
  MainWindow.cpp
  WorkAreaPanel.cpp)
add_library(seisview::app ALIAS seisview_app)
set_target_properties(seisview_app PROPERTIES AUTOMOC ON AUTOUIC ON
                                              AUTOUIC_SEARCH_PATHS ${PROJECT_SOURCE_DIR}/ui)
target_include_directories(seisview_app PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_app PUBLIC seisview::segy seisview::workarea seisview::volume
                                          seisview_options Qt5::Widgets Qt5::Concurrent)

add_executable(seisview main.cpp)
target_link_libraries(seisview PRIVATE seisview_app)
target_link_libraries(seisview PRIVATE VTK::GUISupportQt)
target_compile_definitions(seisview PRIVATE SEISVIEW_VERSION="${PROJECT_VERSION}")
