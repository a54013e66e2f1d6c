# scene: a work area as a VTK scene (image data over the map, seisview's ray caster as a VTK volume
# mapper, slices, colour maps, transfer presets). VTK, no Qt.
add_library(seisview_scene
  ColorMaps.cpp
  ImageFiles.cpp
  ImageQuad.cpp
  ImprovedVolumeMapper.cpp
  Scene.cpp
  SceneAnnotations.cpp
  SectionProp.cpp
  SurveyFrame.cpp
  TransferPresets.cpp
  VtkBridge.cpp
  VtkMappers.cpp
  WellActors.cpp
  WellDisplays.cpp
  WindowCapture.cpp)
add_library(seisview::scene ALIAS seisview_scene)
target_include_directories(seisview_scene PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seisview_scene
  PUBLIC seisview::render seisview::volume seisview::workarea seisview::wells seisview_options
         VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume
  PRIVATE nlohmann_json::nlohmann_json VTK::CommonMath VTK::FiltersCore VTK::RenderingOpenGL2
          VTK::RenderingVolumeOpenGL2 VTK::IOImage VTK::RenderingAnnotation
          VTK::RenderingFreeType PNG::PNG)
# The scene's own translation units create VTK's OpenGL objects through the object factories.
vtk_module_autoinit(TARGETS seisview_scene
                    MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
                            VTK::RenderingFreeType)

# Offscreen rendering on OSMesa with GLX stand-ins for GLEW (DESIGN.md, "Offscreen rendering").
# Only for executables that always render offscreen (seis, the scene tests, render_bench), never
# for the Qt app: link it FIRST (libOSMesa must come before libGL) and set ENABLE_EXPORTS on the
# executable so that GLEW finds the stand-ins.
find_library(OSMESA_LIBRARY OSMesa)
if(OSMESA_LIBRARY)
  add_library(seisview_offscreen STATIC offscreen/OsmesaGlx.cpp offscreen/OffscreenWindow.cpp)
  add_library(seisview::offscreen ALIAS seisview_offscreen)
  target_include_directories(seisview_offscreen PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(seisview_offscreen
    PUBLIC ${OSMESA_LIBRARY} seisview::render seisview_options
           VTK::CommonCore VTK::RenderingCore VTK::RenderingOpenGL2)
  vtk_module_autoinit(TARGETS seisview_offscreen MODULES VTK::RenderingOpenGL2)
  set(SEISVIEW_HAVE_OFFSCREEN ON PARENT_SCOPE)
else()
  message(STATUS "seisview: OSMesa not found: no offscreen rendering (seis render, scene tests)")
  set(SEISVIEW_HAVE_OFFSCREEN OFF PARENT_SCOPE)
endif()
