# tools: the `seis` command. The library holds the subcommands; main() only wires the streams.
add_library(seisview_tools
  ConvertCommand.cpp
  HeadersCommand.cpp
  ScanArguments.cpp
  ScanCommand.cpp
  ScanReport.cpp
  Seis.cpp
  SynthCommand.cpp
  WorkAreaCommands.cpp)
target_include_directories(seisview_tools PUBLIC ${PROJECT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seisview_tools PUBLIC seisview::segy seisview::workarea seisview::volume
                                     PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(seis main.cpp)
target_link_libraries(seis PRIVATE seisview_tools seisview_options)
