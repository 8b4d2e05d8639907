find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
endif()
add_executable(strata main.cpp session.cpp cmd_render.cpp cmd_validate.cpp cmd_compare.cpp
  cmd_bench.cpp cmd_nodes.cpp cmd_reference.cpp tradeoff.cpp denoise_target.cpp
  cmd_test.cpp golden.cpp golden_settings.cpp golden_report.cpp pass_progress.cpp cmd_info.cpp
  work_scaling.cpp)
target_link_libraries(strata PRIVATE strata_nodes)

# strata batch: jobs files, shards, Slurm; its build id (git commit, uncommitted changes) is
# regenerated at every build, so resume never trusts outputs of other code.
target_sources(strata PRIVATE cmd_batch.cpp batch_plan.cpp batch_run.cpp batch_status.cpp
  slurm.cpp ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp)
target_link_libraries(strata PRIVATE strata_batch)
add_custom_target(strata_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/build_id.cmake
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
  target_sources(strata PRIVATE cmd_edit.cpp)
  target_link_libraries(strata PRIVATE strata_editor)
  target_compile_definitions(strata PRIVATE STRATA_HAVE_EDITOR=1)
endif()
