dgpos_module(fusion DEPS core geodesy ins gnss)
# The real-data tests (integrate_test.cpp) read drive-0708 through io; the library itself never uses io.
if(TARGET dgpos_fusion_tests)
  target_link_libraries(dgpos_fusion_tests PRIVATE dgpos_io)
endif()
