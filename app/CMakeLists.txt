find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
endif()
# app/ in rooms by job: cli/ the command front ends (one cmd_*.cpp per subcommand, the shared
# session and the terminal's progress line), farm/ batch and Slurm, measure/ the drivers that
# measure (golden references and tests, the tradeoff and scaling benches, the denoise target),
# editor/ the node editor. GL-free logic lives below in core/ (core/batch, core/stats).
add_executable(strata cli/main.cpp cli/session.cpp cli/pass_progress.cpp cli/cmd_render.cpp
  cli/cmd_validate.cpp cli/cmd_compare.cpp cli/compare_sequence.cpp cli/cmd_bench.cpp cli/cmd_nodes.cpp
  cli/cmd_reference.cpp cli/cmd_test.cpp cli/cmd_info.cpp cli/render_shot.cpp cli/shot_movie.cpp
  measure/tradeoff.cpp measure/denoise_target.cpp measure/golden.cpp measure/golden_settings.cpp
  measure/golden_report.cpp measure/work_scaling.cpp measure/test_reports.cpp)
target_include_directories(strata PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata PRIVATE strata_nodes)

# strata batch: jobs files, shards, Slurm; its build id (git commit, uncommitted changes) is
# regenerated at every build, so resume never trusts outputs of other code.
target_sources(strata PRIVATE cli/cmd_batch.cpp farm/batch_plan.cpp farm/batch_run.cpp
  farm/batch_status.cpp farm/slurm.cpp ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp)
target_link_libraries(strata PRIVATE strata_batch)
add_custom_target(strata_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/farm/build_id.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp VERBATIM)
add_dependencies(strata strata_build_id)
if(TARGET CLI11::CLI11)
  target_link_libraries(strata PRIVATE CLI11::CLI11)
else()
  target_include_directories(strata PRIVATE ${CLI11_INCLUDE_DIR})
endif()

# `strata edit` needs a window (GLFW) and Dear ImGui; the lean build goes without.
option(STRATA_WITH_EDITOR "The node editor (strata edit): GLFW + Dear ImGui" ON)
if(STRATA_WITH_EDITOR)
  if(NOT LIBYAML_FOUND)
    message(FATAL_ERROR "libyaml (libyaml-dev) is needed by the editor, which saves in place: bash scripts/setup.sh")
  endif()
  find_package(glfw3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  add_subdirectory(editor)
  target_sources(strata PRIVATE cli/cmd_edit.cpp)
  target_link_libraries(strata PRIVATE strata_editor)
  target_compile_definitions(strata PRIVATE STRATA_HAVE_EDITOR=1)
endif()
