include(GoogleTest)

# Where the shared real data lies (../shared/data beside the checkout); tests skip without it, and
# fail without it when CI is set.
set(SEISVIEW_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data")

add_library(seisview_test_support STATIC support/TestSupport.cpp)
target_include_directories(seisview_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(seisview_test_support PUBLIC GTest::gtest seisview_options
                                            PRIVATE OpenSSL::Crypto)
target_compile_definitions(seisview_test_support
                           PRIVATE SEISVIEW_SHARED_DATA="${SEISVIEW_SHARED_DATA}")

# Mesa's OSMesa leaks its framebuffers (tests/scene/lsan-osmesa.supp): for the tests that render.
set(SEISVIEW_OSMESA_LSAN_OPTIONS
    "suppressions=${CMAKE_CURRENT_SOURCE_DIR}/scene/lsan-osmesa.supp:print_suppressions=0")

add_subdirectory(segy)
add_subdirectory(volume)
add_subdirectory(render)
add_subdirectory(workarea)
add_subdirectory(borehole)
add_subdirectory(wells)
add_subdirectory(tools)
add_subdirectory(fuzz)
if(SEISVIEW_WITH_VTK AND SEISVIEW_HAVE_OFFSCREEN)
  add_subdirectory(scene)
endif()
if(SEISVIEW_WITH_VTK)
  add_subdirectory(app)
endif()
