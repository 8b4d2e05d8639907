# Fuzz targets: the graph loader with the compiler and the saver, the `--set` parser, the
# editor's script parser, the strict volume header checks and batch jobs files. Each builds twice:
#  - fuzz_replay_<t> (any compiler): replays the seed corpus and every regression case; ctest
#    runs it in the ordinary build and, under ASan + UBSan, in the sanitizer build;
#  - fuzz_<t> (STRATA_FUZZ=ON, clang with libFuzzer): scripts/test-fuzz.sh runs each with a fixed
#    seed and run count in CI, scripts/fuzz.sh open-ended.
set(STRATA_FUZZ_TARGETS graph set script volume_header jobs)
find_path(STRATA_GLFW_INCLUDE GLFW/glfw3.h)  # key codes only, for the script parser

if(STRATA_FUZZ)
  add_custom_target(fuzz_targets)
endif()
foreach(t ${STRATA_FUZZ_TARGETS})
  set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp)
  if(t STREQUAL "script")
    if(NOT STRATA_GLFW_INCLUDE)
      continue()
    endif()
    list(APPEND srcs ${PROJECT_SOURCE_DIR}/app/editor/script_parse.cpp)
  endif()
  add_executable(fuzz_replay_${t} ${srcs} replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE strata_nodes strata_batch)
  target_include_directories(fuzz_replay_${t} PRIVATE ${PROJECT_SOURCE_DIR}/app ${STRATA_GLFW_INCLUDE})
  if(STRATA_BUILD_TESTS)
    add_test(NAME fuzz.replay.${t}
      COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
        ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  if(STRATA_FUZZ)
    add_executable(fuzz_${t} ${srcs})
    target_link_libraries(fuzz_${t} PRIVATE strata_nodes strata_batch)
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/app ${STRATA_GLFW_INCLUDE})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${t})
  endif()
endforeach()
