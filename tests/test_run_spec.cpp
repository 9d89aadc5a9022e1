// The typed run spec: every choice parses from its name and prints back to it, bad names are
// an InputError naming the field and the choices, and the derived counts are right.
#include <gtest/gtest.h>

#include "swarmform/error.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform {
namespace {

template <class E>
void expect_round_trip() {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i) {
    const E value = static_cast<E>(i);
    EXPECT_EQ(parse_enum<E>(to_string(value)), value);
    EXPECT_EQ(enum_from_int<E>(static_cast<int>(i)), value);
  }
  EXPECT_FALSE(parse_enum<E>("nonsense").has_value());
  EXPECT_FALSE(enum_from_int<E>(-1).has_value());
  EXPECT_FALSE(enum_from_int<E>(static_cast<int>(EnumNames<E>::names.size())).has_value());
}

TEST(RunSpec, EveryChoiceRoundTrips) {
  expect_round_trip<Method>();
  expect_round_trip<Clock>();
  expect_round_trip<Vendor>();
  expect_round_trip<VendorMix>();
  EXPECT_EQ(to_string(Method::kWhole), "whole");
  EXPECT_EQ(to_string(VendorMix::kMixed), "mixed");
  EXPECT_EQ(choices<VendorMix>(), "cyclonedds, fastdds or mixed");
  EXPECT_EQ(choices<Clock>(), "lockstep or realtime");
}

TEST(RunSpec, BadNameIsAnInputErrorWithTheFieldAndTheChoices) {
  try {
    parse_enum<Clock>("sometimes", "plan.yaml", "clock");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "plan.yaml");
    EXPECT_EQ(e.field(), "clock");
    EXPECT_EQ(e.problem(), "'sometimes': use lockstep or realtime");
  }
  EXPECT_EQ(parse_enum<Method>("whole", "f", "method"), Method::kWhole);
}

TEST(RunSpec, GroupsAndVendors) {
  Scenario s;
  s.patterns.resize(3);
  EXPECT_EQ(group_count(s, Method::kGrouped), 3);
  EXPECT_EQ(group_count(s, Method::kWhole), 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(vendor_of(VendorMix::kCycloneDds, i), Vendor::kCycloneDds);
    EXPECT_EQ(vendor_of(VendorMix::kFastDds, i), Vendor::kFastDds);
    EXPECT_EQ(vendor_of(VendorMix::kMixed, i), i % 2 ? Vendor::kCycloneDds : Vendor::kFastDds);
  }
}

TEST(RunSpec, DomainAndNetworkChecks) {
  EXPECT_EQ(domain_problem(0), "");
  EXPECT_EQ(domain_problem(kMaxDomain), "");
  EXPECT_NE(domain_problem(kMaxDomain + 1).find("domain 233"), std::string::npos);
  EXPECT_NE(domain_problem(-1).find("domain -1"), std::string::npos);
  EXPECT_EQ(network_problem(NetworkSpec{}), "");
  EXPECT_NE(network_problem({"10.0.0.300", {"127.0.0.1"}, 50}).find("address"), std::string::npos);
  EXPECT_NE(network_problem({"127.0.0.1", {"host"}, 50}).find("peers"), std::string::npos);
  EXPECT_NE(network_problem({"127.0.0.1", {}, 50}).find("peers"), std::string::npos);
  EXPECT_NE(network_problem({"127.0.0.1", {"127.0.0.1"}, 120}).find("max participants"),
            std::string::npos);
}

TEST(RunSpec, ExitCodes) {
  EXPECT_EQ(exit_code_of(InputError("f", "x", "bad")), kExitBadInput);
  EXPECT_EQ(exit_code_of(InfeasibleError("no room")), kExitBadInput);
  EXPECT_EQ(exit_code_of(std::runtime_error("lost")), kExitNotFormed);
}

}  // namespace
}  // namespace swarmform
