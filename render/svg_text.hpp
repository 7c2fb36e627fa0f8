#pragma once
// Text inside standalone SVG documents (the charts of render/): XML escaping of every label and
// fixed-point coordinates.
#include <string>

namespace tpgx::render {

// &, <, >, " and ' as XML entities.
std::string xml_escape(const std::string& text);
// A coordinate with 2 decimals ("12.50").
std::string svg_number(double x);

}  // namespace tpgx::render
