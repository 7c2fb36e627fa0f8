#pragma once
// The colours of every picture, in one place, so the graph, the trajectory image and the docs
// agree.
#include <cstdint>
#include <string>

namespace tpgx::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
};

// "#rrggbb", or "#rrggbbaa" when not opaque (Graphviz's colour syntax).
std::string hex_colour(Rgba colour);
// Linear interpolation per channel, t in [0, 1].
Rgba mix(Rgba from, Rgba to, double t);
Rgba with_alpha(Rgba colour, std::uint8_t alpha);

// The four headings of the drone forest's actions.
enum class Heading : std::uint8_t { kForward = 0, kLeft = 1, kBackward = 2, kRight = 3 };

namespace palette {
// Trajectory image.
inline constexpr Rgba kOutside{217, 217, 217};      // beyond the area
inline constexpr Rgba kArea{250, 250, 245};         // the area the UAV must stay in
inline constexpr Rgba kStaticTree{46, 125, 50};     // green
inline constexpr Rgba kMovingTree{0, 131, 143};     // teal, at the shown step
inline constexpr Rgba kTreeSweep{0, 131, 143, 46};  // faint teal band a moving tree swept
inline constexpr Rgba kGoal{251, 192, 45};          // amber goal line
inline constexpr Rgba kForward{21, 101, 192};       // blue
inline constexpr Rgba kLeft{239, 108, 0};           // orange
inline constexpr Rgba kBackward{198, 40, 40};       // red
inline constexpr Rgba kRight{123, 31, 162};         // purple
inline constexpr Rgba kStart{0, 0, 0};              // black disc
inline constexpr Rgba kEnd{255, 255, 255};          // white disc in a black ring
inline constexpr Rgba kEndRing{0, 0, 0};
inline constexpr Rgba kCollision{255, 234, 0};  // yellow disc under a black cross
inline constexpr Rgba kCollisionCross{0, 0, 0};
inline constexpr Rgba kUav{66, 66, 66};                // the body at the shown step
inline constexpr Rgba kBeamRead{0, 184, 212};          // cyan: beams the decision read
inline constexpr Rgba kBeamUnread{120, 120, 120, 60};  // faint grey: the other beams

// Graph.
inline constexpr Rgba kTeamFill{255, 255, 255};
inline constexpr Rgba kRootFill{255, 248, 225};
inline constexpr Rgba kActionFill{232, 240, 254};
inline constexpr Rgba kEdge{66, 66, 66};
inline constexpr Rgba kUsageLow{144, 202, 249};  // an edge that won once
inline constexpr Rgba kUsageHigh{13, 71, 161};   // the edge that won most
inline constexpr Rgba kNeverWon{158, 158, 158};
inline constexpr Rgba kPath{211, 47, 47};  // a decision's path
inline constexpr Rgba kPathFill{255, 235, 238};
inline constexpr Rgba kOffPath{189, 189, 189};  // greyed out beside a highlighted path
}  // namespace palette

Rgba heading_colour(Heading heading);

}  // namespace tpgx::render
