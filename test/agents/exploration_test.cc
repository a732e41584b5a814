// Epsilon schedules: constant, linear and exponential decay over env steps.
#include "agents/exploration.h"

#include <catch2/catch.hpp>
#include <cmath>

namespace fullcycle::agents {
namespace {

TEST_CASE("constant epsilon never changes", "[exploration]") {
  ExplorationConfig config;  // the authors' constant 0.1
  config.schedule = EpsilonScheduleKind::kConstant;
  config.start = 0.1;
  const EpsilonSchedule schedule(config);
  CHECK(schedule.Value(0) == 0.1);
  CHECK(schedule.Value(1000000) == 0.1);
}

TEST_CASE("linear epsilon reaches its end after decay_steps and stays", "[exploration]") {
  ExplorationConfig config;
  config.schedule = EpsilonScheduleKind::kLinear;
  config.start = 1.0;
  config.end = 0.1;
  config.decay_steps = 100;
  const EpsilonSchedule schedule(config);
  CHECK(schedule.Value(0) == 1.0);
  CHECK(schedule.Value(50) == Approx(0.55).epsilon(1e-12));
  CHECK(schedule.Value(100) == Approx(0.1).epsilon(1e-12));
  CHECK(schedule.Value(5000) == Approx(0.1).epsilon(1e-12));
  CHECK(schedule.Value(-3) == 1.0);
}

TEST_CASE("exponential epsilon decays by e every decay_steps towards end", "[exploration]") {
  ExplorationConfig config;
  config.schedule = EpsilonScheduleKind::kExponential;
  config.start = 1.0;
  config.end = 0.05;
  config.decay_steps = 200;
  const EpsilonSchedule schedule(config);
  CHECK(schedule.Value(0) == 1.0);
  CHECK(schedule.Value(200) == Approx(0.05 + 0.95 / std::exp(1.0)).epsilon(1e-12));
  CHECK(schedule.Value(400) < schedule.Value(200));
  CHECK(schedule.Value(100000) == Approx(0.05).epsilon(1e-9));
}

}  // namespace
}  // namespace fullcycle::agents
