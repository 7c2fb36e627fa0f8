#include "webview/report_page.hpp"

#include <stdexcept>

namespace tpgx::webview {
namespace {

constexpr std::string_view kDataPlaceholder = "{{REPORT_DATA}}";

}  // namespace

std::string script_safe_json(const nlohmann::ordered_json& data) {
  const std::string text =
      data.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  // Outside strings, JSON's syntax has no '<', '>' or '&', so escaping every one is exact.
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string index_html(const nlohmann::ordered_json& data) {
  const std::string_view page = embedded_asset("report.html");
  const auto at = page.find(kDataPlaceholder);
  if (at == std::string_view::npos)
    throw std::logic_error("report.html has no " + std::string(kDataPlaceholder) + " placeholder");
  const std::string json = script_safe_json(data);
  std::string out;
  out.reserve(page.size() + json.size());
  out.append(page.substr(0, at)).append(json).append(page.substr(at + kDataPlaceholder.size()));
  return out;
}

}  // namespace tpgx::webview
