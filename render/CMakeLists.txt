# render/: pictures of agents and episodes (docs/render.md). Graphs through Graphviz (libcgraph +
# libgvc), trajectory images through a backend-free scene drawn by OSMesa, PNG through libpng.
# Knows core/ only: never explain/, webview/ or cli/.
add_library(tpgx_render STATIC
  graph_dot.cpp
  graph_layout.cpp
  line_chart.cpp
  svg_text.cpp
  importance_chart.cpp
  colours.cpp
  trajectory_scene.cpp
  raster_backend.cpp
  osmesa_backend.cpp
  trajectory_image.cpp
  png_writer.cpp)
target_include_directories(tpgx_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_render
  PUBLIC tpgx_tpg tpgx_forest tpgx_util
  PRIVATE PkgConfig::GRAPHVIZ PkgConfig::OSMESA PNG::PNG)
tpgx_unity(tpgx_render)
