# CLI-level regression tests (tests/regression/*.sh|*.py run by ctest).
file(GLOB regression_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/test_*.sh)
foreach(s ${regression_scripts})
  get_filename_component(n ${s} NAME_WE)
  add_test(NAME regression.${n} COMMAND bash ${s})
  set_tests_properties(regression.${n} PROPERTIES LABELS "regression"
    ENVIRONMENT "DGPOS=$<TARGET_FILE:dgpos>;DGPOS_SOURCE_DIR=${PROJECT_SOURCE_DIR};DGPOS_SHARED_DIR=${DGPOS_SHARED_DIR}")
endforeach()
