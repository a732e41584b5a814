// The shared environment conformance suite: every environment and every decorator passes it.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "env/numpy_rng.h"
#include "env/types.h"

namespace fullcycle::test {

inline void CheckObservation(const std::vector<float>& obs, const env::EnvSpec& spec) {
  REQUIRE(static_cast<int>(obs.size()) == spec.ObsSize());
  for (float x : obs) {
    REQUIRE(std::isfinite(x));
    REQUIRE(x >= spec.obs_low);
    REQUIRE(x <= spec.obs_high);
  }
}

// Random rollouts with resets, bounds, flags, bad actions, seeding and Clone().
inline void CheckEnvConformance(env::Env& e, int steps = 400, std::uint64_t seed = 7) {
  const env::EnvSpec spec = e.Spec();
  REQUIRE(spec.obs_rows > 0);
  REQUIRE(spec.obs_features > 0);
  REQUIRE(spec.num_actions == env::kNumActions);
  REQUIRE(spec.obs_low <= spec.obs_high);

  SECTION("random rollouts stay finite, in bounds, and reset after done") {
    env::NumpyRng actions(seed);
    CheckObservation(e.Reset(seed).obs, spec);
    int episodes = 1;
    for (int t = 0; t < steps; ++t) {
      const int a = static_cast<int>(actions.Integers(spec.num_actions));
      const env::StepResult r = e.Step(a);
      CheckObservation(r.obs, spec);
      REQUIRE(std::isfinite(r.reward));
      REQUIRE(r.info.action == a);
      REQUIRE(std::isfinite(r.info.speed));
      REQUIRE(r.info.crashed == (r.info.rewards.collision == 1.0));
      if (r.terminated || r.truncated) {
        const env::ResetResult reset = e.Reset(std::nullopt);
        CheckObservation(reset.obs, spec);
        ++episodes;
      }
    }
    REQUIRE(episodes > 1);
  }

  SECTION("actions outside 0..4 are rejected") {
    e.Reset(seed);
    REQUIRE_THROWS_AS(e.Step(-1), std::out_of_range);
    REQUIRE_THROWS_AS(e.Step(spec.num_actions), std::out_of_range);
  }

  SECTION("the same seed gives the same first observation") {
    const auto first = e.Reset(seed).obs;
    e.Step(1);
    REQUIRE(e.Reset(seed).obs == first);
  }

  SECTION("a clone continues exactly like the original") {
    env::NumpyRng actions(seed + 1);
    e.Reset(seed);
    for (int t = 0; t < 5; ++t) e.Step(static_cast<int>(actions.Integers(spec.num_actions)));
    const auto copy = e.Clone();
    for (int t = 0; t < 60; ++t) {
      const int a = static_cast<int>(actions.Integers(spec.num_actions));
      const env::StepResult x = e.Step(a);
      const env::StepResult y = copy->Step(a);
      REQUIRE(x.obs == y.obs);
      REQUIRE(x.reward == y.reward);
      REQUIRE(x.terminated == y.terminated);
      REQUIRE(x.truncated == y.truncated);
      if (x.terminated || x.truncated)
        REQUIRE(e.Reset(std::nullopt).obs == copy->Reset(std::nullopt).obs);
    }
  }
}

}  // namespace fullcycle::test
