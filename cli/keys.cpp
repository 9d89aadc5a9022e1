// `swarmform keys DIR`: the DDS-Security key set of a launch plan's or a run's processes
// (deploy/README.md, "Security").
#include <fmt/format.h>

#include <chrono>

#include "run.hpp"
#include "swarmform/error.hpp"
#include "swarmform/node/options.hpp"

namespace swarmform::cli {

void add_keys_options(CLI::App* cmd, KeysOptions& o) {
  cmd->add_option("dir", o.dir, "the key set's folder (made if missing)")->required();
  auto* plan =
      cmd->add_option("--plan", o.plan, "identities for every process of this launch plan");
  auto* scenario = cmd->add_option("--scenario", o.run.scenario,
                                   "identities for the processes `swarmform run SCENARIO` starts "
                                   "(with the same layout options)");
  plan->excludes(scenario);
  cmd->add_option("--seed", o.run.seed, "with --scenario: the run's seed");
  node::add_enum_option(*cmd, "--method", o.run.spec.method, "with --scenario: the run's method");
  cmd->add_option("--robots-per-agent", o.run.robots_per_agent,
                  "with --scenario: as for `swarmform run`");
  cmd->add_option("--groups-per-agent", o.run.groups_per_agent,
                  "with --scenario: as for `swarmform run`");
  cmd->add_option("--domain", o.run.spec.domain,
                  "with --scenario: the DDS domain the key set is for (default 0; a plan names "
                  "its own)");
  cmd->add_option("--days", o.days, "how long the identities stay valid (default 3650)");
  cmd->add_flag("--new-ca", o.new_ca,
                "replace the folder's CA: every identity it signed stops being trusted");
}

int make_keys(const KeysOptions& o) {
  if (o.plan.empty() && o.run.scenario.empty())
    throw InputError("command line", "--plan",
                     "name the processes: --plan PLAN or --scenario SCENARIO");
  if (o.days < 1 || o.days > 36500)
    throw InputError("command line", "--days", fmt::format("{}: must be 1..36500", o.days));
  std::vector<transport::IdentitySpec> ids;
  transport::KeystoreOptions ko;
  if (!o.plan.empty()) {
    const launch::LaunchPlan plan = launch::load_plan(o.plan);
    ids = plan_identities(plan);
    ko.domain = plan.spec.domain;
  } else {
    ids = run_identities(o.run);
    ko.domain = o.run.spec.domain;
  }
  ko.not_after = std::chrono::system_clock::now() + std::chrono::hours(24) * o.days;
  ko.new_ca = o.new_ca;
  transport::make_keystore(o.dir, ids, ko);
  fmt::print(
      "keys: {} identities for domain {} in {} (CA key in {}/private: keep it on this host)\n"
      "  every host needs ca.cert.pem, governance.p7s and the folders of its own processes\n",
      ids.size(), ko.domain, o.dir, o.dir);
  return kExitDone;
}

}  // namespace swarmform::cli
