// The built-in stroke font: A-Z and 0-9 as polylines, sampled at evenly spaced points along
// their strokes for any requested count.
#pragma once

#include <string>
#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

using Polyline = std::vector<Vec2>;

// True for 'A'-'Z' and '0'-'9' (lower case is accepted as upper case).
bool has_glyph(char c);

// The strokes of a glyph in font units (cell 4 wide and 6 high, origin bottom-left).
// Throws std::invalid_argument for a character without a glyph.
const std::vector<Polyline>& glyph_strokes(char c);

// `count` points (count >= 1) spread evenly by arc length over the glyph's strokes, all distinct.
// Deterministic. Throws std::invalid_argument for a character without a glyph or count < 1.
Points glyph_points(char c, int count);

}  // namespace swarmform
