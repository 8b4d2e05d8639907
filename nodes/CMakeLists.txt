add_library(strata_nodes STATIC
  builtin.cpp shader_bindings.cpp sample_counter.cpp
  volume.cpp transfer_function.cpp environment.cpp environment_sampling.cpp camera.cpp surfaces.cpp
  cut_shapes.cpp cutaway.cpp cut_bindings.cpp cut_links.cpp
  first_hit.cpp iso_beauty.cpp shade.cpp ambient_occlusion.cpp scatter_common.cpp scatter.cpp
  fast_scatter.cpp transmission.cpp composite.cpp output.cpp
  light_cache.cpp extinction_bricks.cpp spherical_harmonics.cpp paper_lobe.cpp denoise.cpp)
target_include_directories(strata_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_nodes PUBLIC strata_core strata_io)
