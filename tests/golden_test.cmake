# One golden graph test, run as a user runs it: `strata test` on tests/golden/NAME.golden.yaml
# (references in tests/golden/NAME/), JUnit XML and, per failing layer, a z-map and a difference
# image in WORK_DIR/NAME/. A graph in graphs/ without a golden test fails here.
set(settings ${GOLDEN_DIR}/${NAME}.golden.yaml)
if(NOT EXISTS ${settings})
  message(FATAL_ERROR "graphs/${NAME}.yaml has no golden test (${settings}): "
    "run scripts/update-goldens.sh, review the new references and commit them")
endif()
execute_process(COMMAND ${STRATA} test ${settings} -o ${WORK_DIR} --junit ${WORK_DIR}/${NAME}.xml
  ${EXTRA} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "golden test ${NAME} failed (${rc}); images in ${WORK_DIR}/${NAME}/")
endif()
