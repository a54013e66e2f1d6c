# wells: the well store (SQLite file or PostgreSQL server) and the files it imports. No VTK, no Qt.
add_library(seisview_wells
  Connection.cpp
  SqliteConnection.cpp
  PostgresConnection.cpp
  Schema.cpp
  WellStore.cpp
  ImportSource.cpp)
add_library(seisview::wells ALIAS seisview_wells)
target_include_directories(seisview_wells PUBLIC ${PROJECT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seisview_wells PUBLIC seisview::borehole seisview_options
                                     PRIVATE SQLite::SQLite3 PkgConfig::LIBPQ)
