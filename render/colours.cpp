#include "render/colours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tpgx::render {

std::string hex_colour(Rgba c) {
  char text[10];
  if (c.a == 255)
    std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  else
    std::snprintf(text, sizeof text, "#%02x%02x%02x%02x", c.r, c.g, c.b, c.a);
  return text;
}

Rgba mix(Rgba from, Rgba to, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const auto channel = [t](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * t));
  };
  return {channel(from.r, to.r), channel(from.g, to.g), channel(from.b, to.b),
          channel(from.a, to.a)};
}

Rgba with_alpha(Rgba colour, std::uint8_t alpha) {
  colour.a = alpha;
  return colour;
}

Rgba heading_colour(Heading heading) {
  switch (heading) {
    case Heading::kForward:
      return palette::kForward;
    case Heading::kLeft:
      return palette::kLeft;
    case Heading::kBackward:
      return palette::kBackward;
    case Heading::kRight:
      return palette::kRight;
  }
  return palette::kForward;
}

}  // namespace tpgx::render
