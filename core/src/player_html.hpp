// The self-contained HTML player of a run: the page, its script and the run's data in one
// file, with no network access.
#pragma once

#include <string>

#include "swarmform/render.hpp"

namespace swarmform {

// Frames beyond this many positions in all are thinned to every k-th step (k is recorded).
inline constexpr std::size_t kPlayerMaxPositions = 1'500'000;

std::string player_html(const RunRecord& run);

}  // namespace swarmform
