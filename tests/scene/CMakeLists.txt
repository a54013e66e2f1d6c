# Scene tests without a display: rendering through OSMesa (seisview_offscreen first on the link
# line, the GLX stand-ins exported to GLEW).
add_executable(scene_tests
  AnnotationsSceneTest.cpp
  ClipSceneTest.cpp
  ColorMapsTest.cpp
  ExportedVtiTest.cpp
  GeoreferencedSceneTest.cpp
  InteractiveCorrectionTest.cpp
  KrigedSceneTest.cpp
  SceneRenderTest.cpp
  SceneTest.cpp
  SceneTestSupport.cpp
  SectionSceneTest.cpp
  WellSceneTest.cpp
  ../workarea/Version1WorkArea.cpp)  # ExportedVtiTest: version 1 work areas in a scene
set_target_properties(scene_tests PROPERTIES ENABLE_EXPORTS ON)
target_include_directories(scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/workarea)
# VTK::IOXML: exported .vti files read back as ParaView reads them (ExportedVtiTest).
target_link_libraries(scene_tests PRIVATE seisview::offscreen seisview::scene seisview::workarea
                                          seisview::volume seisview_test_support GTest::gtest_main
                                          VTK::RenderingCore VTK::RenderingVolume
                                          VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
                                          VTK::CommonCore VTK::CommonDataModel
                                          VTK::IOXML nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS scene_tests
                    MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
target_compile_definitions(scene_tests PRIVATE
  SEISVIEW_SCENE_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  SEISVIEW_SCENE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(scene_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "LSAN_OPTIONS=${SEISVIEW_OSMESA_LSAN_OPTIONS}")
