# report.html inlines the dygraphs chart library from Debian's libjs-dygraphs (MIT), embedded
# into the binary at build time so the report opens offline and dgpos needs no run-time file.
set(DYGRAPHS_DIR /usr/share/javascript/dygraphs CACHE PATH "libjs-dygraphs folder")
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_dygraphs.cpp)
add_custom_command(OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DIN=${DYGRAPHS_DIR}/dygraph.min.js -DOUT=${embedded}.js.cpp -DNAME=kDygraphsJs -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMAND ${CMAKE_COMMAND} -DIN=${DYGRAPHS_DIR}/dygraph.min.css -DOUT=${embedded}.css.cpp -DNAME=kDygraphsCss -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMAND ${CMAKE_COMMAND} -E cat ${embedded}.js.cpp ${embedded}.css.cpp > ${embedded}
  DEPENDS ${DYGRAPHS_DIR}/dygraph.min.js ${DYGRAPHS_DIR}/dygraph.min.css ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding dygraphs into the report module")
dgpos_module(report DEPS core)
target_sources(dgpos_report PRIVATE ${embedded})
