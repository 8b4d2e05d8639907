find_package(GTest REQUIRED)
include(GoogleTest)

add_library(strata_test_support STATIC support/test_support.cpp)
target_include_directories(strata_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_test_support PUBLIC strata_nodes GTest::gtest)
target_compile_definitions(strata_test_support PUBLIC STRATA_BINARY="$<TARGET_FILE:strata>"
  STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(strata_test_support strata)

# Structural tests: no GL anywhere.
add_executable(test_graph graph_load_test.cpp graph_compile_test.cpp graph_save_test.cpp
  graph_editor_test.cpp denoise_validation_test.cpp
  sampling_test.cpp compare_test.cpp)
target_link_libraries(test_graph PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_graph DISCOVERY_MODE PRE_TEST)

# GL tests on whatever EGL gives (llvmpipe here).
add_executable(test_gl executor_cache_test.cpp first_hit_test.cpp furnace_test.cpp
  composite_test.cpp output_test.cpp shader_library_test.cpp layer_stack_test.cpp
  stability_test.cpp denoise_test.cpp reuse_test.cpp)
target_link_libraries(test_gl PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_gl DISCOVERY_MODE PRE_TEST)

# GPU estimators against the double-precision CPU reference.
add_executable(test_reference reference_test.cpp reference/cpu_reference.cpp)
target_link_libraries(test_reference PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_reference DISCOVERY_MODE PRE_TEST)

# Volume readers, against fixtures written by ITK and by hand.
add_executable(test_io volume_io_test.cpp)
target_link_libraries(test_io PRIVATE strata_test_support GTest::gtest_main)
if(STRATA_WITH_ITK)
  target_include_directories(test_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(test_io PRIVATE ${ITK_LIBRARIES})
  target_compile_definitions(test_io PRIVATE STRATA_TEST_ITK=1)
endif()
gtest_discover_tests(test_io DISCOVERY_MODE PRE_TEST)

# The command line as a user meets it: bad input, batch behaviour, compare exit codes.
add_executable(test_cli cli_test.cpp bad_input_test.cpp)
target_link_libraries(test_cli PRIVATE strata_test_support GTest::gtest_main)
gtest_discover_tests(test_cli DISCOVERY_MODE PRE_TEST)

# Golden graph tests: every graph in graphs/ rendered small with a fixed seed, compared layer
# by layer with tests/golden/ through `strata compare`. Refresh: scripts/update-goldens.sh
file(GLOB STRATA_GRAPHS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/graphs/*.yaml)
foreach(graph ${STRATA_GRAPHS})
  get_filename_component(name ${graph} NAME_WE)
  add_test(NAME golden.${name}
    COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata> -DGRAPH=${graph} -DNAME=${name}
      -DGOLDEN_DIR=${CMAKE_CURRENT_SOURCE_DIR}/golden -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden
      -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cmake)
endforeach()

# The editor in a real window: each test runs under its own Xvfb (xvfb-run, from the project's
# setup). They share one lock so two X servers never race for a display number.
if(STRATA_WITH_EDITOR)
  find_program(XVFB_RUN xvfb-run)
  if(NOT XVFB_RUN)
    message(WARNING "xvfb-run not found: the editor tests will fail; scripts/setup.sh installs it")
    set(XVFB_RUN xvfb-run)
  endif()
  add_executable(test_editor editor_test.cpp)
  target_link_libraries(test_editor PRIVATE strata_test_support GTest::gtest_main)
  foreach(t DragsLinksFromPinToPinAndRefusesIncompatibleOnes GainSliderDragThenUndoAndRedo
      ViewportShowsTheRenderedVolume MovingAGainRerunsOnlyTheComposite QuittingWithUnsavedChangesAsks
      CrashLeavesRecoveryThatTheNextStartOffers ErrorsShowOnTheirNodesWhileTheRestRenders
      BoxSelectDeleteMoveAndDropToAdd ScriptMistakesNameTheLine WithoutADisplayItSaysHowToGetOne
      DenoisedToggleSmoothsTheViewportAndSavesNothing)
    add_test(NAME editor.${t}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:test_editor>
        --gtest_filter=Editor.${t})
    set_tests_properties(editor.${t} PROPERTIES RESOURCE_LOCK xvfb)
  endforeach()
endif()
