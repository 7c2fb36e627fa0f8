tpgx_add_test(test_render
  SOURCES test_graph_dot.cpp test_line_chart.cpp test_trajectory.cpp
  LIBS tpgx_render PkgConfig::GRAPHVIZ)
target_include_directories(test_render PRIVATE ${CMAKE_SOURCE_DIR})
tpgx_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS tpgx_render PkgConfig::GRAPHVIZ)
target_include_directories(test_render_cli PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_render_cli tpg-explain)
