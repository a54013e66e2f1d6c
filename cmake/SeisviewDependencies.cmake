# Every dependency comes from Debian 12; scripts/setup.sh installs them.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of decoded samples in the tests
endif()
if(SEISVIEW_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(SEISVIEW_WITH_VTK)
  # Debian's VTK package needs MPI's C component found first.
  find_package(MPI COMPONENTS C)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel FiltersCore IOImage IOXML ImagingCore
    InteractionStyle InteractionWidgets RenderingCore RenderingOpenGL2 RenderingVolume
    RenderingVolumeOpenGL2 RenderingAnnotation GUISupportQt
    ChartsCore RenderingContext2D RenderingContextOpenGL2 RenderingFreeType)
  find_package(PNG REQUIRED)  # the scene reads reference images with libpng
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets OpenGL Concurrent Test)
  message(STATUS "seisview: VTK ${VTK_VERSION}, Qt ${Qt5_VERSION}")
endif()
# The borehole layer: Eigen for the kriging systems, nanoflann (header only, no CMake package in
# Debian) for the neighbour search.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
# libcsv (Debian libcsv-dev, no CMake package) parses the borehole CSV files.
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIBRARY csv REQUIRED)
# The well store: SQLite (libsqlite3-dev) for a project's file, libpq (libpq-dev, no CMake package
# in Debian, found by pkg-config) for a team's PostgreSQL server; the tests run their own server
# (Debian's postgresql package, initdb and pg_ctl).
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
