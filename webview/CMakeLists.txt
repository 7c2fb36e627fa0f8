# webview/: the HTML decision report (docs/report.md). One self-contained directory per episode:
# index.html with the data embedded as JSON, the page's script and style, the graph SVG and the
# trajectory PNG. The page assets are compiled into the library, so the tool needs no source tree.
set(TPGX_WEBVIEW_ASSETS
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.html
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css)
set(TPGX_WEBVIEW_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(
  OUTPUT ${TPGX_WEBVIEW_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TPGX_WEBVIEW_ASSETS_CPP} "-DASSETS=${TPGX_WEBVIEW_ASSETS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${TPGX_WEBVIEW_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report page assets"
  VERBATIM)

add_library(tpgx_webview STATIC
  base64.cpp
  report_data.cpp
  report_timeline.cpp
  report_page.cpp
  report.cpp
  trace_trajectory.cpp
  ${TPGX_WEBVIEW_ASSETS_CPP})
target_include_directories(tpgx_webview PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_webview
  PUBLIC tpgx_explain tpgx_render tpgx_tpg tpgx_forest tpgx_util nlohmann_json::nlohmann_json)
# base64.cpp: the packed arrays of the embedded data (OpenSSL's encoder, as core/util's SHA-256).
find_package(OpenSSL REQUIRED)
target_link_libraries(tpgx_webview PRIVATE OpenSSL::Crypto)
tpgx_unity(tpgx_webview)
