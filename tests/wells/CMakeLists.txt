# The well store's tests. The PostgreSQL ones run a server of their own (PostgresServer.h): they
# fail, naming the package, when PostgreSQL is not installed. The server is a library of its own:
# the `seis wells` tests (tests/tools) use it too.
add_library(seisview_postgres_test_server STATIC PostgresServer.cpp)
target_include_directories(seisview_postgres_test_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 PRIVATE ${PROJECT_SOURCE_DIR}/src/wells)
target_link_libraries(seisview_postgres_test_server PUBLIC seisview_test_support seisview_options
                                                    PRIVATE seisview::wells Threads::Threads)

set(wells_test_sources
  ConnectionTest.cpp
  WellStoreTest.cpp)
add_executable(wells_tests ${wells_test_sources})
# The tests reach the internal SQL layer (Connection.h) as well as the public header.
target_include_directories(wells_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/wells)
target_link_libraries(wells_tests PRIVATE seisview::wells seisview_postgres_test_server
                                          seisview_test_support GTest::gtest_main Threads::Threads)
gtest_discover_tests(wells_tests DISCOVERY_TIMEOUT 60)
