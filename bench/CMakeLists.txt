# Benchmark programs. They are run by hand (bench/run_segy_bench.sh, bench/run_workarea_bench.sh),
# never by ctest.
add_executable(segy_bench segy_bench.cpp)
target_link_libraries(segy_bench PRIVATE seisview::segy seisview_options benchmark::benchmark)

# The ray caster's inner loop alone, portable and AVX2 (it reaches src/render's internal header).
add_executable(ray_run_bench ray_run_bench.cpp)
target_include_directories(ray_run_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/render)
target_link_libraries(ray_run_bench PRIVATE seisview::render seisview_options benchmark::benchmark)

# The derived caches' checksum against memcpy (it reaches src/render's internal header).
add_executable(cache_checksum_bench cache_checksum_bench.cpp)
target_include_directories(cache_checksum_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/render)
target_link_libraries(cache_checksum_bench PRIVATE seisview::render seisview_options
                                                   benchmark::benchmark)

# A plain program: each of its steps (open, first slices) is a one-time, cold event.
add_executable(workarea_bench workarea_bench.cpp)
target_link_libraries(workarea_bench PRIVATE seisview::volume seisview_options)

# seisview's RayCaster side by side with VTK's two volume mappers, offscreen through OSMesa
# (DESIGN.md, "Offscreen rendering"): seisview_offscreen comes first on the link line (libOSMesa
# before libGL), and the executable exports its GLX stand-ins to GLEW.
if(SEISVIEW_WITH_VTK AND SEISVIEW_HAVE_OFFSCREEN)
  add_executable(render_bench render_bench.cpp)
  set_target_properties(render_bench PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(render_bench PRIVATE
    seisview::offscreen
    seisview::scene seisview::render seisview::segy seisview_options
    VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
    VTK::ChartsCore VTK::RenderingContext2D VTK::RenderingContextOpenGL2)
  vtk_module_autoinit(TARGETS render_bench
                      MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
                              VTK::RenderingContextOpenGL2)
elseif(SEISVIEW_WITH_VTK)
  message(STATUS "seisview: OSMesa not found, render_bench not built")
endif()

# Synthetic boreholes for bench/run_krige_bench.sh (seis krige against R gstat).
add_executable(krige_boreholes krige_boreholes.cpp)
target_link_libraries(krige_boreholes PRIVATE seisview_options)

# seisview's section sampler against vtkImageReslice (bench/run_section_bench.sh): no rendering,
# so no OSMesa.
if(SEISVIEW_WITH_VTK)
  add_executable(section_bench section_bench.cpp)
  target_link_libraries(section_bench PRIVATE
    seisview::volume seisview_options benchmark::benchmark
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::ImagingCore)
endif()

# What a cold and a warm slice read and take, from the mapped volume and from the slice copy, on a
# work area made on the fly (2 GiB by default) and deleted after. A plain program.
add_executable(slice_bench slice_bench.cpp)
target_link_libraries(slice_bench PRIVATE seisview::volume seisview::render seisview::workarea
                                          seisview::segy seisview_options)

# A survey of 1.5 times the machine's memory, made on the fly, rendered from its levels of detail
# under the ray caster's memory budget, and deleted.
add_executable(large_survey_bench large_survey_bench.cpp)
target_link_libraries(large_survey_bench PRIVATE seisview::render seisview_options)
