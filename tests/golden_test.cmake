# One golden graph test: render GRAPH once at the golden size with the test seed, then
# z-test every EXR it writes against the reference mean and variance in tests/golden/NAME/.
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
list(FILTER refs EXCLUDE REGEX "\\.var\\.exr$")
if(NOT refs)
  message(FATAL_ERROR "no reference images in ${GOLDEN_DIR}/${NAME}: run scripts/update-goldens.sh and review them")
endif()
foreach(ref ${refs})
  get_filename_component(file ${ref} NAME)
  get_filename_component(stem ${ref} NAME_WE)
  execute_process(COMMAND ${STRATA} compare ${out}/${file} ${ref}
    --variance ${GOLDEN_DIR}/${NAME}/${stem}.var.exr --z ${GOLDEN_Z} --max-outliers ${GOLDEN_MAX_OUTLIERS}
    --diff ${out}/${file}.diff.png RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${file} differs from its reference (difference image: ${out}/${file}.diff.png)")
  endif()
endforeach()
