# Google Benchmark programs: bench/<module>_bench.cpp -> dgpos_bench_<module>. Timing never gates CI.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(b ${bench_sources})
  get_filename_component(n ${b} NAME_WE)
  add_executable(dgpos_${n} ${b})
  target_link_libraries(dgpos_${n} PRIVATE dgpos_pipeline benchmark::benchmark)
  set_target_properties(dgpos_${n} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
