#!/usr/bin/env bash
# The ORCA step against RVO2 and against an earlier swarmform, interleaved step by step in one
# process, so that the machine's noise hits all three alike (docs/results.md, "The ORCA step
# against RVO2"). Nothing here is built by CMake and RVO2 is never committed: fetch it into a
# scratch folder first.
#   build.sh RVO2_SRC OLD_SWARMFORM_SRC OUT_DIR   (the current tree's build/release must exist)
#   OUT_DIR/ab OLD_SRC NEW_SRC [N RING]...        (default 1000 800)
# OLD_SWARMFORM_SRC is any checkout (git worktree add /tmp/old <rev>); its core is compiled
# here in namespace sf_old. Prints µs per step: old, new, RVO2 on its own run, and RVO2's
# doStep on the new run's states (the same positions, velocities and preferred velocities).
set -euo pipefail
rvo=$1 old=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd) new=$(cd "$here/../.." && pwd)
mkdir -p "$out/old"
flags=(-O3 -DNDEBUG -std=c++20 -I/usr/include/eigen3)
for f in "$old"/core/src/*.cpp; do
  g++ "${flags[@]}" -Dswarmform=sf_old -I"$old/core/include" -I"$old/core/src" -c "$f" \
      -o "$out/old/$(basename "$f" .cpp).o" &
done
wait
g++ "${flags[@]}" -Dswarmform=sf_old -DMAKE=make_old -I"$old/core/include" -I"$here" \
    -c "$here/circle.cpp" -o "$out/circle_old.o"
g++ "${flags[@]}" -DMAKE=make_new -I"$new/core/include" -I"$here" -c "$here/circle.cpp" \
    -o "$out/circle_new.o"
rvo_objs=()
for f in Agent KdTree Line Obstacle RVOSimulator Vector2; do  # RVO2 as its issue says: g++ -O2
  g++ -O2 -std=c++17 -I"$rvo/src" -c "$rvo/src/$f.cc" -o "$out/rvo_$f.o"
  rvo_objs+=("$out/rvo_$f.o")
done
g++ -O2 -std=c++17 -I"$rvo/src" -I"$here" -c "$here/rvo.cpp" -o "$out/rvo.o"
g++ -O2 -I"$here" "$here/main.cpp" "$out/circle_old.o" "$out/circle_new.o" "$out/rvo.o" \
    "$out"/old/*.o "$new/build/release/core/libswarmform_core.a" "${rvo_objs[@]}" \
    -lyaml-cpp -lfmt -lpthread -o "$out/ab"
echo "built $out/ab"
