#include "swarmform/cells.hpp"

#include <algorithm>
#include <cmath>

#include "swarmform/scenario.hpp"
#include "swarmform/step.hpp"

namespace swarmform {

CellGrid::CellGrid(const Scenario& scenario, double reach) : origin_(scenario.workspace.min) {
  const Vec2 size = scenario.workspace.max - scenario.workspace.min;
  const double target = std::max(1.0, scenario.robots.count / double(kRobotsPerCell));
  // Cells as square as the workspace allows, `target` of them, none narrower than `reach`.
  const double side = std::sqrt(size.x() * size.y() / target);
  auto along = [&](double extent) {
    const double by_count = std::round(extent / side);
    const double by_reach = std::floor(extent / std::max(reach, 1e-9));
    return static_cast<int>(std::clamp(std::min(by_count, by_reach), 1.0, double(kMaxPerAxis)));
  };
  nx_ = along(size.x());
  ny_ = along(size.y());
  width_ = size.x() / nx_;
  height_ = size.y() / ny_;
}

int CellGrid::clamp_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / width_)), 0, nx_ - 1);
}
int CellGrid::clamp_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / height_)), 0, ny_ - 1);
}

bool verdict_carries_states(const Scenario& scenario) {
  return CellGrid(scenario, step_reach(ControllerParams::from(scenario))).count() == 1;
}

int CellGrid::cell_of(const Vec2& p) const { return clamp_x(p.x()) * ny_ + clamp_y(p.y()); }

void CellGrid::cells_near(const Vec2& p, double range, std::vector<char>& cells) const {
  cells.resize(static_cast<std::size_t>(count()), 0);
  for (int x = clamp_x(p.x() - range); x <= clamp_x(p.x() + range); ++x)
    for (int y = clamp_y(p.y() - range); y <= clamp_y(p.y() + range); ++y)
      cells[static_cast<std::size_t>(x * ny_ + y)] = 1;
}

}  // namespace swarmform
