# webview/: the report's C++ side (GoogleTest) and the page in a real browser (label "browser").
tpgx_add_test(test_webview SOURCES test_report.cpp LIBS tpgx_webview LABELS webview)

# Agents for the browser test made in code: a long-lived cautious one, and one whose provenance
# and action labels are hostile markup.
add_executable(webview_test_agents webview_test_agents.cpp)
target_link_libraries(webview_test_agents PRIVATE tpgx_explain tpgx_testkit tpgx_tpg)

set(TPGX_BROWSER_DIR ${CMAKE_BINARY_DIR}/webview-browser)
# npm ci of webview/tests' pinned package-lock.json into the build folder (the source tree keeps
# no node_modules); offline from npm's cache first.
add_test(NAME webview_browser_npm
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR}/webview/tests -DDEST=${TPGX_BROWSER_DIR}/node
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.cmake)
add_test(NAME webview_browser_agents COMMAND webview_test_agents ${TPGX_BROWSER_DIR}/agents)
set_tests_properties(webview_browser_npm webview_browser_agents PROPERTIES
                     FIXTURES_SETUP webview_browser LABELS "browser")

find_program(TPGX_NODE node)
if(TPGX_NODE)
  add_test(NAME webview_browser
           COMMAND ${TPGX_NODE} ${CMAKE_SOURCE_DIR}/webview/tests/browser_test.mjs
                   --cli $<TARGET_FILE:tpg-explain>
                   --node-modules ${TPGX_BROWSER_DIR}/node/node_modules
                   --agents ${TPGX_BROWSER_DIR}/agents
                   --fixtures ${TPGX_SHARED_DIR}/fixtures/gegelati
                   --env ${CMAKE_SOURCE_DIR}/examples/envs/static50.json
                   --examples ${CMAKE_SOURCE_DIR}/examples
                   --ppo ${CMAKE_SOURCE_DIR}/examples/agents/ppo_static50.json
                   --out ${TPGX_BROWSER_DIR}
                   --screenshot ${CMAKE_BINARY_DIR}/webview-screenshot.png)
else()
  add_test(NAME webview_browser
           COMMAND sh -c "echo 'node not found: browser test skipped'; [ \"$TPGX_REQUIRE_BROWSER\" = 1 ] && exit 1; exit 77")
endif()
set_tests_properties(webview_browser PROPERTIES FIXTURES_REQUIRED webview_browser LABELS "browser"
                     SKIP_RETURN_CODE 77 TIMEOUT 300)
