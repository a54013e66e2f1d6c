# The Qt workstation under Xvfb: every test function is a ctest test run by `xvfb-run`, which
# starts a private X server (24-bit, GLX through Mesa's llvmpipe), so the suite runs where there
# is no DISPLAY. The tests share a lock: two X servers starting at once may pick the same number.
find_program(XVFB_RUN xvfb-run REQUIRED)
add_executable(app_tests AppTest.cpp)
set_target_properties(app_tests PROPERTIES AUTOMOC ON)
# The wells tests read the shared data (seisview::test::sharedData) and compare the window with
# golden images under golden/ (SEISVIEW_UPDATE_GOLDEN=1 rewrites them; a failing image goes to
# output/ in the build).
target_link_libraries(app_tests PRIVATE seisview_app seisview_test_support Qt5::Test)
target_compile_definitions(app_tests PRIVATE
  SEISVIEW_APP_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  SEISVIEW_APP_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
vtk_module_autoinit(TARGETS app_tests MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
                    VTK::InteractionStyle)
set(app_test_functions
  windowOpensOnWorkArea
  headersStepThroughTraces
  sliceSpinBoxMovesSliceInScene
  transferEditorChangesMapperTables
  editingColourStopsRecoloursVolumeAndSlices
  clipSpinBoxSetsTheSlicesRangeAtAnyPercentile
  volumeBoxSpansTheChosenSlices
  conversionFromDialogCompletes
  cancelledConversionLeavesNothing
  scanCancelsPromptlyAndDialogStaysUsable
  brokenSegyShowsErrorAndWindowStaysUsable
  screenshotShowsSlicesAndVolume
  draggingSliceMovesIt
  cameraDragRendersCoarseThenRefines
  view2dZoomsAndTellsWhatIsUnderTheCursor
  exportWritesPngsOfChosenSize
  settingsPersistBetweenRuns
  bigVolumeIsPreparedOffTheGuiThread
  krigedWorkAreaIsShownAsASurveyIs
  wellsPanelListsTheStoresWells
  wellTubesAndLegendMatchGolden
  wellColumnShowsTheSelectedWell
  krigingFromWindowOpensTheResult
  cancelledKrigingLeavesNothing
  variogramPlotShowsFit
  sectionsFromTheMenus
  clipFromTheMenus
  exportFromTheWindow
  sessionComesBackAfterReopening
  sessionThatDoesNotFitStillOpens
  verticalExaggerationKeepsTheSession
  undoAndRedoSliceMovesTransferAndClip
  windowSizeFollowsTheScreen
  damagedWorkAreaIsMarkedAndRefused
  workAreaDeletedWhileOpen
  volumeCutShortWhileOpenClosesIt
  sliceCopyIsBuiltInTheBackground
  sliceCopyThatCannotBeWrittenLeavesTheSlicesAsTheyWere
  sliceCopyStopsWhenCancelledOrLeft
  rendererMemoryMakesABigSurveyDrawFromItsLevels)
# Under the sanitizers, LeakSanitizer finds 1.1 KB that libdbus (Qt's platform theme) and Mesa's
# DRI driver never free; the driver is unloaded before LeakSanitizer reports, so no suppression
# can name it. ASan and UBSan stay on; leak checking is off for these tests alone (seisview's own
# code leaks nothing there: those three allocations are the whole report).
set(app_sanitizer_environment "")
if(SEISVIEW_SANITIZE)
  set(app_sanitizer_environment "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
foreach(function IN LISTS app_test_functions)
  add_test(NAME app.${function}
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                   $<TARGET_FILE:app_tests> ${function})
  set_tests_properties(app.${function} PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 240
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb;${app_sanitizer_environment}")
endforeach()

# The 2-D view on its own: it paints with QPainter alone, so Qt's offscreen platform serves and
# no X server is started (the test sets QT_QPA_PLATFORM=offscreen itself when run by hand).
add_executable(slice_view_2d_tests SliceView2DTest.cpp)
set_target_properties(slice_view_2d_tests PROPERTIES AUTOMOC ON)
target_link_libraries(slice_view_2d_tests PRIVATE seisview_app Qt5::Test)
add_test(NAME app.sliceView2D COMMAND slice_view_2d_tests)
set_tests_properties(app.sliceView2D PROPERTIES TIMEOUT 120
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${app_sanitizer_environment}")
