add_executable(render_tests BigVolumeTest.cpp CameraWindowCenterTest.cpp ClipIntervalsTest.cpp
                            EmptySpaceTest.cpp LevelsTest.cpp QuantizeProgressTest.cpp QuantizedCacheTest.cpp
                            RayCasterTest.cpp RayRunTest.cpp ReferenceTest.cpp
                            TransferFunctionTest.cpp ClassificationTest.cpp IntervalIteratorTest.cpp
                            UpsampleTest.cpp LevelOfDetailTest.cpp LevelCacheTest.cpp BricksTest.cpp)
# RayRunTest, ClipIntervalsTest, ClassificationTest, IntervalIteratorTest and UpsampleTest reach
# the ray caster's internals (src/render/RayRun.h, ClipIntervals.h, Classification.h,
# IntervalIterator.h, Upsample.h).
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/render)
target_link_libraries(render_tests PRIVATE seisview::render seisview_test_support GTest::gtest_main)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
