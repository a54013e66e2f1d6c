# render: the ray casters (reference and improved) and image metrics. No VTK, no Qt.
add_library(seisview_render
  Bricks.cpp
  Camera.cpp
  Classification.cpp
  IntervalIterator.cpp
  MinMaxGrid.cpp
  QuantizedVolume.cpp
  RayCaster.cpp
  EmptySpace.cpp
  LevelCache.cpp
  Levels.cpp
  RayRun.cpp
  ThreadPool.cpp
  Image.cpp
  Reference.cpp
  TransferFunction.cpp
  Upsample.cpp)
add_library(seisview::render ALIAS seisview_render)
target_include_directories(seisview_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_render PUBLIC seisview::volume seisview_options
                                      PRIVATE Threads::Threads)
# The runs for each instruction set must give the same colours: no fused multiply-adds where a
# target attribute makes them available (GCC contracts by default in C++).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(RayRun.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
