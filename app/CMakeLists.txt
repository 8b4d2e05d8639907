find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
endif()
add_executable(strata main.cpp session.cpp cmd_render.cpp cmd_validate.cpp cmd_compare.cpp
  cmd_bench.cpp cmd_nodes.cpp cmd_reference.cpp tradeoff.cpp
  cmd_test.cpp golden.cpp)
target_link_libraries(strata PRIVATE strata_nodes)
if(TARGET CLI11::CLI11)
  target_link_libraries(strata PRIVATE CLI11::CLI11)
else()
  target_include_directories(strata PRIVATE ${CLI11_INCLUDE_DIR})
endif()

# `strata edit` needs a window (GLFW) and Dear ImGui; the lean build goes without.
option(STRATA_WITH_EDITOR "The node editor (strata edit): GLFW + Dear ImGui" ON)
if(STRATA_WITH_EDITOR)
  find_package(glfw3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  add_subdirectory(editor)
  target_sources(strata PRIVATE cmd_edit.cpp)
  target_link_libraries(strata PRIVATE strata_editor)
  target_compile_definitions(strata PRIVATE STRATA_HAVE_EDITOR=1)
endif()
