find_package(GTest REQUIRED)
include(GoogleTest)

add_library(strata_test_support STATIC support/test_support.cpp support/volume_fixtures.cpp
  support/editor_session.cpp)
target_include_directories(strata_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_test_support PUBLIC strata_nodes GTest::gtest)
target_compile_definitions(strata_test_support PUBLIC STRATA_BINARY="$<TARGET_FILE:strata>"
  STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(strata_test_support strata)

# Test lists are read when the tests run (PRE_TEST); on a loaded machine or under the
# sanitizers listing a GL test binary can pass gtest_discover_tests' 5 s default.
# Structural tests: no GL anywhere.
add_executable(test_graph graph_load_test.cpp graph_compile_test.cpp graph_save_test.cpp
  graph_editor_test.cpp graph_text_save_test.cpp denoise_validation_test.cpp
  sampling_test.cpp compare_test.cpp golden_stats_test.cpp work_plan_test.cpp anim_curve_test.cpp
  graph_animation_test.cpp cut_geometry_test.cpp cut_view_test.cpp camera_path_test.cpp
  temporal_error_test.cpp animation_edit_test.cpp)
target_link_libraries(test_graph PRIVATE strata_test_support GTest::gtest_main)
# The editor's script parser builds without ImGui (GLFW's header for key codes only).
find_path(STRATA_GLFW_HEADER GLFW/glfw3.h)
if(STRATA_GLFW_HEADER)
  target_sources(test_graph PRIVATE script_parse_test.cpp ${PROJECT_SOURCE_DIR}/app/editor/script_parse.cpp)
  target_include_directories(test_graph PRIVATE ${PROJECT_SOURCE_DIR}/app ${STRATA_GLFW_HEADER})
endif()
gtest_discover_tests(test_graph DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# Batch without GL: jobs files, items, shards, manifests, resume.
add_executable(test_batch batch_jobs_test.cpp batch_manifest_test.cpp batch_slurm_args_test.cpp
  old_spellings_test.cpp)
target_link_libraries(test_batch PRIVATE strata_batch strata_test_support GTest::gtest_main)
gtest_discover_tests(test_batch DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# strata batch --slurm on a real single-node Slurm (scripts/slurm-local.sh): Release suite only.
add_executable(test_slurm batch_slurm_test.cpp)
target_link_libraries(test_slurm PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_slurm DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS release_only TIMEOUT 900)

# GL tests on whatever EGL gives (llvmpipe here).
add_executable(test_gl executor_cache_test.cpp first_hit_test.cpp furnace_test.cpp
  composite_test.cpp output_test.cpp shader_library_test.cpp layer_stack_test.cpp
  stability_test.cpp claims_scene_test.cpp claims_passes_test.cpp random_directions_test.cpp
  denoise_test.cpp denoise_sun_test.cpp reuse_test.cpp cutaway_test.cpp camera_path_render_test.cpp)
target_link_libraries(test_gl PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_gl DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# Work in bounded chunks: the same bits as one dispatch, cuts caught, variance as the math says.
add_executable(test_work work_chunks_test.cpp)
target_link_libraries(test_work PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_work DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The README and docs/: every link and anchor resolves, every command shown exists with its flags.
add_executable(test_docs docs_links_test.cpp)
target_link_libraries(test_docs PRIVATE strata_test_support GTest::gtest_main)
if(STRATA_WITH_EDITOR)
  target_compile_definitions(test_docs PRIVATE STRATA_TEST_HAVE_EDITOR=1)
endif()
gtest_discover_tests(test_docs DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# GPU estimators against the double-precision CPU reference.
add_executable(test_reference reference_test.cpp reference_samplers_test.cpp
  reference/cpu_reference.cpp)
target_link_libraries(test_reference PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_reference DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The scattering layers' estimators, the light cache and their numerical sanity (issue 9).
add_executable(test_scatter scatter_estimators_test.cpp light_cache_test.cpp
  stability_scatter_test.cpp reference/cpu_reference.cpp)
target_link_libraries(test_scatter PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_scatter DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# Volume readers, against fixtures written by ITK and by hand.
add_executable(test_io volume_io_test.cpp volume_strict_test.cpp dicom_test.cpp raw_voxels_test.cpp)
target_link_libraries(test_io PRIVATE strata_test_support GTest::gtest_main)
if(STRATA_WITH_ITK)
  target_include_directories(test_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(test_io PRIVATE ${ITK_LIBRARIES})
  target_compile_definitions(test_io PRIVATE STRATA_TEST_ITK=1)
endif()
gtest_discover_tests(test_io DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The command line as a user meets it: bad input, batch behaviour, compare exit codes.
add_executable(test_cli cli_test.cpp bad_input_test.cpp batch_cli_test.cpp batch_shot_test.cpp
  volume_report_test.cpp golden_cli_test.cpp shot_cli_test.cpp old_spellings_cli_test.cpp)
target_link_libraries(test_cli PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_cli DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# Golden graph tests through the user command `strata test`: every graph in graphs/ has
# tests/golden/NAME.golden.yaml and its references in tests/golden/NAME/ (a graph without one
# fails). Refresh: scripts/update-goldens.sh. Power (release_only: long): the perturbations
# marked quick in the preview's and the backlit graph's tests must turn their layers red, at
# two runs each, and the unchanged graphs pass; the full matrix is scripts/golden-power.sh.
file(GLOB STRATA_GRAPHS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/graphs/*.yaml)
foreach(graph ${STRATA_GRAPHS})
  get_filename_component(name ${graph} NAME_WE)
  add_test(NAME golden.${name}
    COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata> -DNAME=${name}
      -DGOLDEN_DIR=${CMAKE_CURRENT_SOURCE_DIR}/golden -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden
      -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cmake)
endforeach()
foreach(name preview backlit)
  add_test(NAME golden_power.${name}
    COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata> -DNAME=${name}
      -DGOLDEN_DIR=${CMAKE_CURRENT_SOURCE_DIR}/golden
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden_power "-DEXTRA=--perturb;--quick;--runs;2"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cmake)
  set_tests_properties(golden_power.${name} PROPERTIES LABELS release_only)
endforeach()

# The editor in a real window: each test runs under its own Xvfb (xvfb-run, from the project's
# setup). They share one lock so two X servers never race for a display number.
if(STRATA_WITH_EDITOR)
  find_program(XVFB_RUN xvfb-run)
  if(NOT XVFB_RUN)
    message(WARNING "xvfb-run not found: the editor tests will fail; scripts/setup.sh installs it")
    set(XVFB_RUN xvfb-run)
  endif()
  add_executable(test_editor editor_test.cpp editor_viewport_test.cpp editor_timeline_test.cpp)
  target_link_libraries(test_editor PRIVATE strata_test_support GTest::gtest_main)
  foreach(t DragsLinksFromPinToPinAndRefusesIncompatibleOnes GainSliderDragThenUndoAndRedo
      ViewportShowsTheRenderedVolume MovingAGainRerunsOnlyTheComposite QuittingWithUnsavedChangesAsks
      CrashLeavesRecoveryThatTheNextStartOffers ErrorsShowOnTheirNodesWhileTheRestRenders
      BoxSelectDeleteMoveAndDropToAdd ScriptMistakesNameTheLine WithoutADisplayItSaysHowToGetOne
      SavingKeepsTheUsersText AStepOutOfViewFailsWithItsLineAndWhatIsVisible
      ThePathPickerChoosesADicomFolder DenoisedToggleSmoothsTheViewportAndSavesNothing
      ALongPassRendersInChunksBetweenUiFramesAndStops
      DraggingACutsHandleMovesItWithUndoAndAPlainDragStillOrbits
      TimelineScrubsKeysAndSavesOnlyTheAnimation TimelinePlaysAndAKeyedSliderSetsItsKey)
    add_test(NAME editor.${t}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:test_editor>
        --gtest_filter=Editor.${t})
    set_tests_properties(editor.${t} PROPERTIES RESOURCE_LOCK xvfb)
  endforeach()
endif()
add_subdirectory(fuzz)  # fuzz targets: their corpus and regression cases replayed (tests/fuzz)
