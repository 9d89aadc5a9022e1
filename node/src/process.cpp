#include "swarmform/node/process.hpp"

#include <fmt/format.h>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "swarmform/error.hpp"
#include "swarmform/sim.hpp"

namespace swarmform::node {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void process_on_signal(int) { g_interrupted.store(true); }

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "--scenario", "cannot read the file");
  std::stringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

agents::Config Process::config() const {
  return {scenario.name, scenario_text, seed, method, clock, ""};
}

Process resolve(const ProcessArgs& a) {
  Process p;
  p.scenario_text = read_text(a.scenario);
  p.scenario = parse_scenario(p.scenario_text, a.scenario);
  p.seed = a.seed.value_or(p.scenario.robots.seed);
  p.method = a.method;
  p.clock = a.clock;
  p.vendor = a.dds;
  p.domain = a.domain;
  if (auto why = domain_problem(a.domain); !why.empty())
    throw InputError("command line", "--domain", why);
  p.network.address = a.address;
  p.network.peers = a.peers.empty() ? std::vector<std::string>{a.address} : a.peers;
  p.network.max_participants_per_host = a.max_participants;
  p.network.twins = a.twins;
  if (a.twins == Twins::kOn && !a.security.empty())
    throw InputError("command line", "--twins",
                     "on: a secured run has no twins (its permissions name the topics it uses)");
  if (auto why = network_problem(p.network); !why.empty())
    throw InputError("command line", "--address, --peers or --max-participants", why);
  if (!(a.lost_after_s >= 0.5 && a.lost_after_s <= 600))
    throw InputError("command line", "--lost-after", "must be 0.5..600 seconds");
  if (!(a.start_timeout_s >= 1 && a.start_timeout_s <= 3600))
    throw InputError("command line", "--start-timeout", "must be 1..3600 seconds");
  if (a.threads < 1 || a.threads > 256)
    throw InputError("command line", "--threads", fmt::format("{}: must be 1..256", a.threads));
  if (auto why = trajectory_every_problem(a.trajectory_every); !why.empty())
    throw InputError("command line", "--trajectory-every", why);
  return p;
}

NodeOptions node_options(const ProcessArgs& a, const Process& p, agents::Role role, int id) {
  std::signal(SIGINT, process_on_signal);
  std::signal(SIGTERM, process_on_signal);
  NodeOptions n;
  n.role = role;
  n.id = id;
  n.host = a.host_name.empty() ? host_name() : a.host_name;
  n.lost_after = std::chrono::milliseconds(static_cast<int>(a.lost_after_s * 1000));
  n.start_timeout = std::chrono::milliseconds(static_cast<int>(a.start_timeout_s * 1000));
  n.interrupted = &g_interrupted;
  if (role != agents::Role::kCoordinator) n.expected_config = p.config();
  return n;
}

void exit_now(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}

void use_huge_pages_for_heap() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  constexpr std::size_t kHeapReserve = std::size_t{256} << 20, kBlock = std::size_t{16} << 20;
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  // Blocks below the mmap threshold (at most 32 MiB in glibc) come from the heap, end to end.
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(2 * kBlock)) != 1) return;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kHeapReserve));
  std::vector<void*> blocks;
  for (std::size_t got = 0; got < kHeapReserve; got += kBlock)
    if (void* b = std::malloc(kBlock)) blocks.push_back(b);
  if (!blocks.empty()) {
    auto lo = reinterpret_cast<std::uintptr_t>(blocks.front()), hi = lo;
    for (void* b : blocks) {
      lo = std::min(lo, reinterpret_cast<std::uintptr_t>(b));
      hi = std::max(hi, reinterpret_cast<std::uintptr_t>(b) + kBlock);
    }
    // Only a heap grown in one piece: elsewhere the range could hold other mappings.
    const bool contiguous = hi - lo <= blocks.size() * (kBlock + 4096);
    const std::uintptr_t begin = (lo + kHuge - 1) & ~(kHuge - 1), end = hi & ~(kHuge - 1);
    if (contiguous && end > begin)
      madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
#endif
}

int guarded_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  auto report = [&](const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", app.get_name(), e.what());
    return exit_code_of(e);
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitDone : kExitBadInput;
  } catch (const std::exception& e) {  // an option's own check (InputError)
    return report(e);
  }
  try {
    return body();
  } catch (const std::exception& e) {  // never a crash: say what went wrong
    return report(e);
  }
}

}  // namespace swarmform::node
