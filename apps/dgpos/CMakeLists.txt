configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/dgpos/version.hpp @ONLY)
# Every cmd_*.cpp registers one subcommand; adding a command is adding a file.
file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(dgpos main.cpp ${cmd_sources})
target_include_directories(dgpos PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dgpos PRIVATE dgpos_pipeline dgpos_io CLI11::CLI11 spdlog::spdlog fmt::fmt)
set_target_properties(dgpos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# `dgpos demo` finds its bundled navigation file here (or through --data).
target_compile_definitions(dgpos PRIVATE DGPOS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
