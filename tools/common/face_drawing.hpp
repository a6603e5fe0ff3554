/// @file
/// Draws a 68-point iBUG face as the usual chains of line segments. Example code.
#pragma once

#include <netsketch/core/shape.hpp>
#include <netsketch/io/svg.hpp>

namespace examples {

/// The iBUG 68 drawing: first index, last index, closed.
struct Chain {
  int first, last;
  bool closed;
};
inline constexpr Chain ibug68_chains[] = {
    {0, 16, false},  {17, 21, false}, {22, 26, false}, {27, 30, false}, {31, 35, false},
    {36, 41, true},  {42, 47, true},  {48, 59, true},  {60, 67, true}};

inline void draw_face(netsketch::SvgDocument& svg, const netsketch::Shape<double>& face,
                      const netsketch::SvgStyle& style) {
  for (const Chain& c : ibug68_chains)
    svg.polyline(face.middleCols(c.first, c.last - c.first + 1), c.closed, style);
}

}  // namespace examples
