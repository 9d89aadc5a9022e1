#include "swarmform/watch/live_view.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmform/agents/data_age.hpp"
#include "swarmform/cells.hpp"

namespace swarmform::watch {

namespace {

constexpr float kNotHeard = std::numeric_limits<float>::quiet_NaN();

const char* state_name(agents::Liveness s) {
  switch (s) {
    case agents::Liveness::kRunning:
      return "running";
    case agents::Liveness::kFinished:
      return "finished";
    case agents::Liveness::kReleased:
      return "released";
  }
  return "unknown";
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

std::string base64(const void* data, std::size_t bytes) {
  std::string out(4 * ((bytes + 2) / 3), '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                static_cast<const unsigned char*>(data), static_cast<int>(bytes));
  out.resize(static_cast<std::size_t>(std::max(n, 0)));
  return out;
}

LiveView::LiveView(ViewOptions options) : o_(std::move(options)) {}

void LiveView::size_for(std::size_t robots) {
  if (robots <= robot_step_.size()) return;
  xy_.resize(2 * robots, kNotHeard);
  goals_.resize(2 * robots, kNotHeard);
  robot_step_.resize(robots, -1);
  robot_ns_.resize(robots, 0);
  unshown_.resize(robots, 0);
}

void LiveView::take(const std::vector<agents::Message>& messages, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto place = [&](std::size_t id, const Vec2& p, std::vector<float>& into) {
    into[2 * id] = static_cast<float>(p.x());
    into[2 * id + 1] = static_cast<float>(p.y());
  };
  for (const auto& m : messages) {
    if (const auto* c = std::get_if<agents::Config>(&m)) {
      take_config(*c);
      if (scenario_) size_for(static_cast<std::size_t>(scenario_->robots.count));
    } else if (const auto* h = std::get_if<agents::Hello>(&m)) {
      for (std::size_t k = 0; k < h->robots.size() && k < h->starts.size(); ++k) {
        const auto id = static_cast<std::size_t>(h->robots[k]);
        size_for(id + 1);
        if (robot_step_[id] < 0) place(id, h->starts[k], xy_);
      }
    } else if (const auto* g = std::get_if<agents::GroupingMsg>(&m)) {
      size_for(g->group_of.size());
      group_of_ = g->group_of;
      book_ = agents::GoalBook(g->group_of, g->goals);
      for (std::size_t id = 0; id < g->starts.size(); ++id)
        if (robot_step_[id] < 0) place(id, g->starts[id], xy_);
      for (std::size_t id = 0; id < g->goals.size(); ++id) place(id, g->goals[id], goals_);
      goals_changed_ = true;
      ++setup_version_;
      if (state_ == RunState::kWaiting) state_ = RunState::kRunning;
    } else if (const auto* s = std::get_if<agents::States>(&m)) {
      Points goals;  // by index, known once the grouping is: until then, positions only
      try {
        goals = book_.goals_of(*s);
      } catch (const std::runtime_error&) {
      }
      take_states(s->step, s->robots, s->states, goals, s->time_ns, now);
    } else if (const auto* v = std::get_if<agents::Verdict>(&m)) {
      take_states(v->step, v->robots, v->states, v->goals, v->time_ns, now);
    } else if (const auto* b = std::get_if<agents::Heartbeat>(&m)) {
      procs_[{static_cast<int>(b->role), b->id}] = {b->host, b->step, b->state, now};
      if (b->role == agents::Role::kCoordinator) {
        coordinator_heard_ = now;
        if (state_ == RunState::kWaiting) state_ = RunState::kRunning;
      }
    } else if (const auto* c = std::get_if<agents::Control>(&m)) {
      if (!c->stop || state_ == RunState::kEnded) continue;
      state_ = RunState::kEnded;
      formed_ = c->formed;
      end_step_ = c->step > 0 ? c->step - 1 : step_;
      reason_ = !c->failure.empty() ? c->failure
                : c->formed         ? ""
                            : "the step limit was reached before every robot was at its goal";
    }
  }
}

void LiveView::take_config(const agents::Config& c) {
  if (config_heard_) return;
  config_heard_ = true;
  scenario_name_ = c.scenario_name;
  clock_ = to_string(c.clock);
  try {
    scenario_ = parse_scenario(c.scenario_yaml, c.scenario_name + " (the run's config)");
    verdict_states_ = c.clock == swarmform::Clock::kLockstep && verdict_carries_states(*scenario_);
  } catch (const std::exception& e) {
    // A pattern from a file this host lacks: the robots are still drawn, without the room.
    scenario_problem_ = e.what();
  }
  ++setup_version_;
  if (state_ == RunState::kWaiting) state_ = RunState::kRunning;
}

void LiveView::take_states(int step, const std::vector<int>& robots,
                           const std::vector<MovingDisk>& states, const Points& goals,
                           std::int64_t time_ns, Clock::time_point now) {
  // Step 0 is the lock step connecting (docs/distributed.md): the starts, which the grouping
  // gave already; the run, its clock and its latency begin with step 1.
  if (robots.empty() || step == 0) return;
  size_for(static_cast<std::size_t>(*std::max_element(robots.begin(), robots.end())) + 1);
  if (step > step_) {
    step_ = step;
    at_newest_ = 0;
  }
  bool applied = false;
  for (std::size_t k = 0; k < robots.size() && k < states.size(); ++k) {
    const auto id = static_cast<std::size_t>(robots[k]);
    if (step < robot_step_[id]) continue;  // best effort: an old sample after a new one
    applied = true;
    if (robot_step_[id] < 0) ++seen_;
    if (step == step_ && robot_step_[id] != step) ++at_newest_;
    robot_step_[id] = step;
    robot_ns_[id] = time_ns;
    unshown_[id] = 1;
    xy_[2 * id] = static_cast<float>(states[k].position.x());
    xy_[2 * id + 1] = static_cast<float>(states[k].position.y());
    if (k < goals.size()) {
      const auto gx = static_cast<float>(goals[k].x()), gy = static_cast<float>(goals[k].y());
      if (gx != goals_[2 * id] || gy != goals_[2 * id + 1]) {
        goals_[2 * id] = gx;
        goals_[2 * id + 1] = gy;
        goals_changed_ = true;
      }
    }
  }
  heard_ms_.add((agents::wall_ns() - time_ns) / 1'000'000);
  if (!applied) return;
  if (!fresh_states_) first_fresh_ = now;
  fresh_states_ = true;
  if (!first_state_) first_state_ = now;
  if (state_ == RunState::kWaiting) state_ = RunState::kRunning;
}

void LiveView::tick(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (state_ != RunState::kRunning || !coordinator_heard_) return;
  if (now - *coordinator_heard_ < o_.lost_after) return;
  state_ = RunState::kEnded;
  end_step_ = step_;
  reason_ = fmt::format(
      "the coordinator fell silent for {:.1f} s before the run ended (killed, stopped or cut "
      "off)",
      ms(now - *coordinator_heard_) / 1000);
}

std::vector<int> LiveView::groups() const {
  std::lock_guard lock(mutex_);
  if (!scenario_ || verdict_states_) return {};
  std::vector<int> g(scenario_->patterns.size());
  for (std::size_t k = 0; k < g.size(); ++k) g[k] = static_cast<int>(k);
  return g;
}

RunState LiveView::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

bool LiveView::heard_run() const {
  std::lock_guard lock(mutex_);
  return config_heard_ || coordinator_heard_.has_value();
}

std::uint64_t LiveView::setup_version() const {
  std::lock_guard lock(mutex_);
  return setup_version_;
}

nlohmann::json LiveView::setup() const {
  std::lock_guard lock(mutex_);
  nlohmann::json j{{"scenario", scenario_name_},
                   {"clock", clock_},
                   {"dds", o_.dds},
                   {"domain", o_.domain},
                   {"robots", robot_step_.size()},
                   {"problem", scenario_problem_}};
  j["group_of"] = group_of_.empty() ? nlohmann::json(nullptr) : nlohmann::json(group_of_);
  if (!scenario_) {
    j["groups"] = 0;
    return j;
  }
  const Scenario& s = *scenario_;
  j["robots"] = std::max<std::size_t>(robot_step_.size(), static_cast<std::size_t>(s.robots.count));
  j["groups"] = s.patterns.size();
  j["dt"] = s.controller.dt;
  j["radius"] = s.robots.radius;
  j["goal_tolerance"] = s.controller.goal_tolerance;
  j["max_steps"] = s.controller.max_steps;
  j["workspace"] = {{"min", {s.workspace.min.x(), s.workspace.min.y()}},
                    {"max", {s.workspace.max.x(), s.workspace.max.y()}}};
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& d : s.obstacles)
    obstacles.push_back({{"center", {d.center.x(), d.center.y()}}, {"radius", d.radius}});
  j["obstacles"] = obstacles;
  nlohmann::json labels = nlohmann::json::array();
  for (const auto& p : s.patterns) labels.push_back(p.label);
  j["labels"] = labels;
  return j;
}

nlohmann::json LiveView::procs(Clock::time_point now) const {
  std::lock_guard lock(mutex_);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, p] : procs_)
    rows.push_back({{"role", agents::role_name(static_cast<agents::Role>(key.first))},
                    {"id", key.second},
                    {"host", p.host},
                    {"step", p.step},
                    {"state", state_name(p.state)},
                    {"age_ms", std::round(ms(now - p.heard))},
                    {"fresh", now - p.heard < o_.lost_after}});
  return {{"procs", rows}};
}

nlohmann::json LiveView::status() const {
  std::lock_guard lock(mutex_);
  const char* names[] = {"waiting", "running", "ended"};
  return {{"state", names[static_cast<int>(state_)]},
          {"formed", formed_},
          {"end_step", end_step_},
          {"reason", reason_}};
}

nlohmann::json LiveView::summary() const {
  nlohmann::json j = status();
  std::lock_guard lock(mutex_);
  j["step"] = step_;
  j["seen"] = seen_;
  j["processes"] = procs_.size();
  j["lag_ms"] = {{"p50", lag_ms_.quantile(0.5)},
                 {"p95", lag_ms_.quantile(0.95)},
                 {"max", lag_ms_.max()},
                 {"frames", lag_ms_.total()}};
  j["heard_ms"] = {{"p50", heard_ms_.quantile(0.5)},
                   {"p95", heard_ms_.quantile(0.95)},
                   {"max", heard_ms_.max()},
                   {"samples", heard_ms_.total()}};
  return j;
}

bool LiveView::frame_due(Clock::time_point now, Clock::duration wait) const {
  std::lock_guard lock(mutex_);
  const auto robots = static_cast<int>(robot_step_.size());  // the run's, once its config came
  return fresh_states_ && (at_newest_ >= robots || now - first_fresh_ >= wait);
}

std::shared_ptr<const Frame> LiveView::make_frame(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (!fresh_states_) return frame_;
  auto f = std::make_shared<Frame>();
  f->seq = ++seq_;
  if (goals_changed_) ++goals_version_;
  goals_changed_ = false;
  f->goals_version = goals_version_;
  f->goals = frame_ && frame_->goals_version == goals_version_
                 ? frame_->goals
                 : base64(goals_.data(), goals_.size() * sizeof(float));
  // Robots at their goals and the error of each group (Fig. 5), from the latest states.
  const std::size_t groups = scenario_ ? scenario_->patterns.size() : 1;
  std::vector<double> errors(std::max<std::size_t>(groups, 1), 0.0);
  const double tolerance = scenario_ ? scenario_->controller.goal_tolerance : 0.05;
  int at_goal = 0;
  std::int64_t oldest_new_ns = std::numeric_limits<std::int64_t>::max();
  for (std::size_t id = 0; id < robot_step_.size(); ++id) {
    if (unshown_[id]) oldest_new_ns = std::min(oldest_new_ns, robot_ns_[id]);
    unshown_[id] = 0;
    if (robot_step_[id] < 0 || std::isnan(goals_[2 * id])) continue;
    const double e = std::hypot(static_cast<double>(xy_[2 * id]) - goals_[2 * id],
                                static_cast<double>(xy_[2 * id + 1]) - goals_[2 * id + 1]);
    if (e <= tolerance) ++at_goal;
    const int g = id < group_of_.size() ? group_of_[id] : 0;
    if (g >= 0 && static_cast<std::size_t>(g) < errors.size())
      errors[static_cast<std::size_t>(g)] += e;
  }
  const std::int64_t made_ns = agents::wall_ns();
  lag_ms_.add((made_ns - oldest_new_ns) / 1'000'000);
  const double dt = scenario_ ? scenario_->controller.dt : 0.0;
  const nlohmann::json head{{"seq", f->seq},
                            {"step", step_},
                            {"sim_time", step_ * dt},
                            {"wall_time", first_state_ ? ms(now - *first_state_) / 1000 : 0.0},
                            {"at_goal", at_goal},
                            {"seen", seen_},
                            {"errors", errors},
                            {"published_ms", static_cast<double>(oldest_new_ns) / 1e6},
                            {"sent_ms", static_cast<double>(made_ns) / 1e6}};
  std::string body = head.dump();
  body.pop_back();  // the closing brace: positions (and, per client, goals) follow
  body += ",\"positions\":\"" + base64(xy_.data(), xy_.size() * sizeof(float)) + "\"";
  f->body = std::move(body);
  fresh_states_ = false;
  frame_ = f;
  return frame_;
}

std::shared_ptr<const Frame> LiveView::last_frame() const {
  std::lock_guard lock(mutex_);
  return frame_;
}

}  // namespace swarmform::watch
