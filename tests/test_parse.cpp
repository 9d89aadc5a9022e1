#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "swarmform/parse.hpp"

using namespace swarmform;

TEST(Parse, Ipv4) {
  for (const char* good : {"10.0.0.2", "127.0.0.1", "0.0.0.0", "255.255.255.255"})
    EXPECT_TRUE(is_ipv4(good)) << good;
  for (const char* bad :
       {"", "10.0.0.256", "10.0.0", "10.0.0.1.2", "a.b.c.d", " 10.0.0.1", "::1", "host"})
    EXPECT_FALSE(is_ipv4(bad)) << bad;
}

TEST(Parse, IdRanges) {
  EXPECT_EQ(parse_id_ranges("4", 5), (std::vector<int>{4}));
  EXPECT_EQ(parse_id_ranges("0-3", 4), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parse_id_ranges("0-3,8,10-11", 12), (std::vector<int>{0, 1, 2, 3, 8, 10, 11}));
  EXPECT_EQ(parse_id_ranges("8,0-1", 9), (std::vector<int>{8, 0, 1}));  // text order
  EXPECT_EQ(parse_id_ranges("0-1, 3", 4), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(parse_id_ranges("2-2", 3), (std::vector<int>{2}));
}

TEST(Parse, BadIdRangesThrowTheProblem) {
  struct Case {
    const char* text;
    int count;
    const char* problem;
  };
  const Case cases[] = {
      {"", 4, "expected numbers or ranges"},
      {"a", 4, "expected numbers or ranges"},
      {"1,", 4, "expected numbers or ranges"},
      {",1", 4, "expected numbers or ranges"},
      {"1-", 4, "expected numbers or ranges"},
      {"-1", 4, "expected numbers or ranges"},
      {"1-2-3", 4, "expected numbers"},
      {"1.5", 4, "expected numbers"},
      {"3-1", 4, "ranges ascending"},
      {"0-4", 4, "0..3"},
      {"4", 4, "0..3"},
      {"0", 0, "ids must be in"},
      {"0-3,2", 4, "twice"},
      {"1,1", 4, "twice"},
  };
  for (const auto& c : cases) {
    try {
      parse_id_ranges(c.text, c.count);
      ADD_FAILURE() << "no error for '" << c.text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos)
          << c.text << ": " << e.what();
    }
  }
}
