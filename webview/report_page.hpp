#pragma once
// The report page itself: the assets compiled into the library (webview/assets/, embedded by
// embed_assets.cmake) and the index.html built from report.html with the data embedded as JSON.
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace tpgx::webview {

// The text of an asset of webview/assets/ ("report.html", "report.js", "report.css"). Throws
// std::out_of_range for any other name.
std::string_view embedded_asset(std::string_view name);

// JSON text that is safe inside <script type="application/json">: compact, invalid UTF-8
// replaced, and every '<', '>' and '&' written as \u003c, \u003e, \u0026, so no string can
// close the element (</script>) or open a comment (<!--). JSON.parse reads it back unchanged.
std::string script_safe_json(const nlohmann::ordered_json& data);

// report.html with `data` in its <script type="application/json" id="data"> element.
std::string index_html(const nlohmann::ordered_json& data);

}  // namespace tpgx::webview
