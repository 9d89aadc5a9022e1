// Small text parsers shared by the scenario, launch plans and the command lines.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swarmform {

// A dotted IPv4 address, such as 10.0.0.2.
bool is_ipv4(std::string_view text);

// "0-31", "4", "0-3,8,10-11" -> ids in text order, each in 0..count-1, ranges ascending, no id
// twice; blanks around numbers are allowed. Throws std::invalid_argument with the problem
// (without the text itself).
std::vector<int> parse_id_ranges(std::string_view text, int count);

// The inverse: ascending ids as ranges, "0-3,8,10-11".
std::string format_id_ranges(const std::vector<int>& sorted_ids);

}  // namespace swarmform
