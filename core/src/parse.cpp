#include "swarmform/parse.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string>

namespace swarmform {

bool is_ipv4(std::string_view text) {
  in_addr a{};
  return inet_pton(AF_INET, std::string(text).c_str(), &a) == 1;
}

namespace {

// Blanks around a number are allowed: plans write "0-3, 8" (std::stoi took them before).
int to_int(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw std::invalid_argument("expected numbers or ranges like 0-31 or 4,7");
  return v;
}

}  // namespace

std::vector<int> parse_id_ranges(std::string_view text, int count) {
  std::vector<int> ids;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view part = text.substr(start, comma - start);
    const std::size_t dash = part.find('-');
    const int first = to_int(part.substr(0, dash));
    const int last = dash == std::string_view::npos ? first : to_int(part.substr(dash + 1));
    if (first < 0 || last >= count || first > last)
      throw std::invalid_argument("ids must be in 0.." + std::to_string(count - 1) +
                                  " and ranges ascending");
    for (int i = first; i <= last; ++i) ids.push_back(i);
    start = comma + 1;
  }
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("names an id twice");
  return ids;
}

std::string format_id_ranges(const std::vector<int>& ids) {
  std::string text;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!text.empty()) text += ',';
    text += std::to_string(ids[i]);
    if (j > i) text += '-' + std::to_string(ids[j]);
    i = j + 1;
  }
  return text;
}

}  // namespace swarmform
