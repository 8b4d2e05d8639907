# One golden graph test: render GRAPH at the golden size and seed, then `strata compare` every
# EXR it writes with tests/golden/NAME/. The settings here and in scripts/update-goldens.sh
# must agree (they read tests/golden/settings.cmake).
include(${GOLDEN_DIR}/settings.cmake)
set(out ${WORK_DIR}/${NAME})
file(REMOVE_RECURSE ${out})
file(MAKE_DIRECTORY ${out})
execute_process(COMMAND ${STRATA} render ${GRAPH} -o ${out} --size ${GOLDEN_SIZE} --seed ${GOLDEN_SEED}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (${rc})")
endif()
file(GLOB refs ${GOLDEN_DIR}/${NAME}/*.exr)
if(NOT refs)
  message(FATAL_ERROR "no reference images in ${GOLDEN_DIR}/${NAME}: run scripts/update-goldens.sh and review them")
endif()
foreach(ref ${refs})
  get_filename_component(file ${ref} NAME)
  execute_process(COMMAND ${STRATA} compare ${out}/${file} ${ref} --max-rmse ${GOLDEN_MAX_RMSE}
    --diff ${out}/${file}.diff.png RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${file} differs from its reference (difference image: ${out}/${file}.diff.png)")
  endif()
endforeach()
