# The node editor: a canvas drawn on ImGui's draw lists, an inspector generated from the node
# declarations, a live viewport, and a script player that drives it all with real input events.
add_library(strata_editor STATIC
  editor_app.cpp
  editor_app_files.cpp
  editor_window.cpp
  canvas.cpp canvas_node.cpp canvas_menus.cpp
  canvas_layout.cpp
  inspector.cpp inspector_keys.cpp
  timeline.cpp
  param_widgets.cpp
  viewport.cpp cut_overlay.cpp
  display_pass.cpp
  live_render.cpp
  log_panel.cpp
  file_browser.cpp
  recovery.cpp
  script.cpp
  script_parse.cpp
  ui_marks.cpp
  port_style.cpp)
target_include_directories(strata_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(strata_editor PUBLIC strata_nodes PRIVATE glfw PkgConfig::IMGUI)
