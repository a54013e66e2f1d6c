# app: the Qt workstation. The widgets live in a library so that the QtTest tests drive the same
# code as the `seisview` executable; main() only sets up the OpenGL format and the application.
# It draws through GLX under Qt and never links the OSMesa stand-ins (DESIGN.md, "Offscreen
# rendering").
set(app_headers
  ${PROJECT_SOURCE_DIR}/include/seisview/app/AmplitudeHistogram.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/AxisTicks.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/ColorBarWidget.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/ConvertJob.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/CreateWorkAreaDialog.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/ErrorMessage.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/HeadersPanel.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/JobProgress.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/KrigeDialog.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/MainWindow.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/SceneView3D.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/SectionTools.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/Session.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/SlicesPanel.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/SliceView2D.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/TransferFunctionEditor.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/UndoCommands.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/VariogramPlot.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/VerticalExaggerationDialog.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/WellColumnWidget.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/WellsPanel.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/WorkAreaPanel.h
  ${PROJECT_SOURCE_DIR}/include/seisview/app/WorkAreaText.h)
add_library(seisview_app
  ${app_headers}
  AmplitudeHistogram.cpp
  AxisTicks.cpp
  ColorBarWidget.cpp
  ConvertJob.cpp
  CreateWorkAreaDialog.cpp
  ErrorMessage.cpp
  HeadersPanel.cpp
  KrigeDialog.cpp
  MainWindow.cpp
  SceneView3D.cpp
  SectionTools.cpp
  Session.cpp
  SlicesPanel.cpp
  SliceView2D.cpp
  TransferFunctionEditor.cpp
  UndoCommands.cpp
  VariogramPlot.cpp
  VerticalExaggerationDialog.cpp
  WellColumnWidget.cpp
  WellsPanel.cpp
  WorkAreaPanel.cpp
  WorkAreaText.cpp)
add_library(seisview::app ALIAS seisview_app)
set_target_properties(seisview_app PROPERTIES AUTOMOC ON AUTOUIC ON
                                              AUTOUIC_SEARCH_PATHS ${PROJECT_SOURCE_DIR}/ui)
target_include_directories(seisview_app PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_app PUBLIC seisview::segy seisview::workarea seisview::volume
                                          seisview::scene seisview::borehole seisview::wells
                                          seisview_options Qt5::Widgets
                                          Qt5::Concurrent VTK::GUISupportQt
                                          VTK::InteractionStyle VTK::InteractionWidgets
                                          VTK::RenderingOpenGL2)

add_executable(seisview main.cpp)
target_link_libraries(seisview PRIVATE seisview_app)
# VTK's factories (OpenGL2 render window, volume mappers) register through module initialisation.
vtk_module_autoinit(TARGETS seisview MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
                    VTK::InteractionStyle)
target_compile_definitions(seisview PRIVATE SEISVIEW_VERSION="${PROJECT_VERSION}")
