cmake_minimum_required(VERSION 3.16)
project(seisview VERSION 0.1.0 DESCRIPTION "Seismic interpretation workstation" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEISVIEW_WITH_VTK "Find VTK and Qt (the scene and app layers need them)" ON)
option(SEISVIEW_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEISVIEW_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
include(CTest)

include(cmake/SeisviewWarnings.cmake)
include(cmake/SeisviewDependencies.cmake)

add_subdirectory(src/segy)
add_subdirectory(src/tools)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(SEISVIEW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
