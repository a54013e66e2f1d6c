# The fuzz targets' entries (FuzzEntries.h), a library shared by the libFuzzer programs and the
# regression test in tests/fuzz; the libFuzzer programs themselves with SEISVIEW_BUILD_FUZZERS.
add_library(seisview_fuzz_entries STATIC
  FuzzSupport.cpp
  SegyEntry.cpp
  ManifestEntry.cpp
  WorkAreaEntry.cpp
  BoreholeEntry.cpp
  TransferPresetEntry.cpp
  # The transfer presets without the VTK scene library: TransferPresets.cpp knows no VTK, and
  # ColorMaps.cpp only vtkLookupTable (VTK's CommonCore, below).
  ${PROJECT_SOURCE_DIR}/src/scene/TransferPresets.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/ColorMaps.cpp
  ${PROJECT_SOURCE_DIR}/src/render/TransferFunction.cpp)
target_include_directories(seisview_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/include)
if(TARGET VTK::CommonCore)
  target_link_libraries(seisview_fuzz_entries PRIVATE VTK::CommonCore)
else()
  # Without SEISVIEW_WITH_VTK: Debian's VTK headers and CommonCore alone, not its CMake package.
  find_path(SEISVIEW_VTK_INCLUDE_DIR vtkLookupTable.h PATH_SUFFIXES vtk-9.1 REQUIRED)
  find_library(SEISVIEW_VTK_COMMONCORE vtkCommonCore-9.1 REQUIRED)
  target_include_directories(seisview_fuzz_entries SYSTEM PRIVATE ${SEISVIEW_VTK_INCLUDE_DIR})
  target_link_libraries(seisview_fuzz_entries PRIVATE ${SEISVIEW_VTK_COMMONCORE})
endif()
target_link_libraries(seisview_fuzz_entries
  PUBLIC seisview_options
  PRIVATE seisview::segy seisview::workarea seisview::volume seisview::borehole seisview::wells
          nlohmann_json::nlohmann_json)

if(SEISVIEW_BUILD_FUZZERS)
  add_custom_target(seisview_fuzzers)
  foreach(target segy manifest workarea borehole transfer_preset)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE seisview_fuzz_entries)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(seisview_fuzzers fuzz_${target})
  endforeach()
endif()
