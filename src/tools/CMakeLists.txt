# tools: the `seis` command. The library holds the subcommands; main() only wires the streams.
add_library(seisview_tools
  ConvertCommand.cpp
  ExportCommand.cpp
  HeadersCommand.cpp
  Interrupt.cpp
  KrigeCommand.cpp
  PrepareCommand.cpp
  ScanArguments.cpp
  ScanCommand.cpp
  ScanReport.cpp
  Seis.cpp
  WellsCommand.cpp
  SynthCommand.cpp
  WorkAreaCommands.cpp)
target_include_directories(seisview_tools PUBLIC ${PROJECT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seisview_tools PUBLIC seisview::segy seisview::workarea seisview::volume
                                            seisview::borehole seisview::wells
                                     PRIVATE seisview::render CLI11::CLI11 nlohmann_json::nlohmann_json)

# seis render: the scene layer offscreen. seisview_offscreen goes first on seis's link line
# (libOSMesa before libGL) and seis exports its GLX stand-ins to GLEW (DESIGN.md, "Offscreen
# rendering").
if(SEISVIEW_WITH_VTK AND SEISVIEW_HAVE_OFFSCREEN)
  target_sources(seisview_tools PRIVATE RenderCommand.cpp)
  target_compile_definitions(seisview_tools PRIVATE SEISVIEW_WITH_RENDER_COMMAND)
  target_link_libraries(seisview_tools PRIVATE seisview::offscreen seisview::scene)
endif()

add_executable(seis main.cpp)
if(SEISVIEW_WITH_VTK AND SEISVIEW_HAVE_OFFSCREEN)
  set_target_properties(seis PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(seis PRIVATE seisview::offscreen)
  vtk_module_autoinit(TARGETS seis MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
endif()
target_link_libraries(seis PRIVATE seisview_tools seisview_options)
