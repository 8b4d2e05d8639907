# strata_core: graph model, compiler, executor, GL, sampling math, raw volumes, the golden
# statistics (stats/: no GL). No format libraries.
add_library(strata_core STATIC
  base/atomic_file.cpp
  graph/diagnostics.cpp graph/value.cpp graph/node_decl.cpp graph/graph.cpp
  graph/param_view.cpp graph/registry.cpp graph/graph_yaml.cpp graph/graph_yaml_values.cpp
  graph/graph_yaml_load.cpp graph/graph_yaml_save.cpp graph/yaml_spans.cpp graph/graph_text_save.cpp
  graph/compiler.cpp
  graph/graph_editor.cpp graph/graph_editor_lists.cpp graph/graph_editor_animation.cpp
  graph/animation_edit.cpp
  gl/context.cpp gl/objects.cpp gl/shader_library.cpp gl/loop_probe.cpp
  exec/gpu_services.cpp exec/node_impl.cpp exec/executor.cpp exec/accumulator.cpp
  exec/work_plan.cpp exec/chunked_work.cpp
  sampling/paper_sampling.cpp
  io/volume_raw.cpp io/volume_check.cpp io/nifti_header.cpp io/nrrd_header.cpp
  io/metaimage_header.cpp io/dicom_meta.cpp io/image_compare.cpp
  anim/curve.cpp anim/animation.cpp anim/camera_path.cpp graph/graph_animation.cpp
  graph/graph_camera_path.cpp
  cut/cut_geometry.cpp cut/cut_view.cpp
  stats/reference_stats.cpp stats/reference_builder.cpp stats/layer_tests.cpp stats/student_t.cpp
  stats/temporal_error.cpp)
target_include_directories(strata_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_core PUBLIC PkgConfig::EPOXY yaml-cpp glm::glm ZLIB::ZLIB)
if(LIBYAML_FOUND)
  target_link_libraries(strata_core PRIVATE PkgConfig::LIBYAML)
  target_compile_definitions(strata_core PRIVATE STRATA_HAVE_LIBYAML=1)
endif()
target_compile_definitions(strata_core PUBLIC STRATA_SHADER_DIR="${STRATA_SHADER_DIR}")

# strata_batch: jobs files, items, shards, manifests, resume. No GL: unit-tested like the compiler.
# The jobs-file parser is its own translation unit, a pure function of the text (fuzzable alone).
add_library(strata_batch STATIC
  batch/jobs_file.cpp batch/jobs_names.cpp batch/jobs_settings.cpp batch/items.cpp batch/plan.cpp
  batch/content_hash.cpp batch/manifest.cpp batch/resume.cpp batch/stale_temps.cpp batch/slurm_args.cpp)
target_link_libraries(strata_batch PUBLIC strata_core)

# strata_io: the format libraries, each optional so the lean build stays possible.
add_library(strata_io STATIC)
target_link_libraries(strata_io PUBLIC strata_core)
if(STRATA_WITH_OIIO)
  # Debian's OpenImageIO CMake config names tools from other packages; pkg-config does not.
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  target_sources(strata_io PRIVATE io/image_oiio.cpp)
  target_link_libraries(strata_io PRIVATE PkgConfig::OIIO)
else()
  target_sources(strata_io PRIVATE io/image_missing.cpp)
endif()
if(STRATA_WITH_ITK)
  target_sources(strata_io PRIVATE io/volume_itk.cpp io/volume_dicom.cpp io/itk_messages.cpp)
  target_include_directories(strata_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(strata_io PRIVATE ${ITK_LIBRARIES})
else()
  target_sources(strata_io PRIVATE io/volume_formats_missing.cpp)
endif()
