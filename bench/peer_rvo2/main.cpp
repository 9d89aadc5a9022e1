// bench/peer_rvo2 (see build.sh): the three runs interleaved step by step.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "runner.hpp"
// ab <old src> <new src> [n ring]...: the three step-interleaved, microseconds per step each.
int main(int argc, char** argv) {
  for (int a = 3; a + 1 < argc || a == 3; a += 2) {
    const int n = a + 1 < argc ? std::atoi(argv[a]) : 1000;
    const double ring = a + 1 < argc ? std::atof(argv[a + 1]) : 800;
    std::unique_ptr<Runner> r[3] = {std::unique_ptr<Runner>(make_old(n, ring, argv[1])),
                                    std::unique_ptr<Runner>(make_new(n, ring, argv[2])),
                                    std::unique_ptr<Runner>(make_rvo(n, ring))};
    std::unique_ptr<Runner> shadow(make_shadow(n, r[1].get()));
    bool live[3] = {true, true, true};
    while (live[0] || live[1] || live[2])
      for (int k = 0; k < 3; ++k)
        if (live[k]) {
          if (k == 1) shadow->step();  // on the states new is about to step from
          live[k] = r[k]->step();
        }
    std::printf("       rvo2 on new's states: %7.1f us over %d steps, new/that %.3f\n",
                shadow->seconds / shadow->steps * 1e6, shadow->steps,
                (r[1]->seconds / r[1]->steps) / (shadow->seconds / shadow->steps));
    double us[3];
    for (int k = 0; k < 3; ++k) us[k] = r[k]->seconds / r[k]->steps * 1e6;
    std::printf(
        "%5d robots: old %7.1f us (%d steps)  new %7.1f us (%d steps)  rvo2 %7.1f us (%d steps)  "
        "new/old %.3f  new/rvo2 %.3f  old/rvo2 %.3f\n",
        n, us[0], r[0]->steps, us[1], r[1]->steps, us[2], r[2]->steps, us[1] / us[0], us[1] / us[2],
        us[0] / us[2]);
    std::fflush(stdout);
    if (a + 1 >= argc) break;
  }
}
