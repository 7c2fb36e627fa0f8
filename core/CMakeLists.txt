# core/ knows nothing of explain, render, webview or cli (docs/architecture.md).
add_subdirectory(util)
add_subdirectory(forest)
add_subdirectory(corridor)
add_subdirectory(env)
add_subdirectory(tpg)
add_subdirectory(train)
add_subdirectory(ppo)
add_subdirectory(dist)
