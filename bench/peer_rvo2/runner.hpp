// bench/peer_rvo2 (see build.sh): one circle run, stepped from outside.
#pragma once
#include <vector>
struct Runner {
  virtual ~Runner() = default;
  virtual bool step() = 0;  // false once formed / limit
  // positions, velocities, preferred velocities (x, y each) of the states before the next step
  virtual void export_state(std::vector<float>* out) const { (void)out; }
  double seconds = 0;
  int steps = 0;
};
Runner* make_old(int n, double ring, const char* src);
Runner* make_new(int n, double ring, const char* src);
Runner* make_rvo(int n, double ring);
Runner* make_shadow(int n, const Runner* of);  // RVO2's doStep on another runner's states
