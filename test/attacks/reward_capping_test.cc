// Reward capping (Eq. 8): conformance, then hand-computed sequences for both scopes.
#include "attacks/reward_capping.h"

#include <catch2/catch.hpp>
#include <vector>

#include "env/highway_env.h"
#include "env/state_io.h"
#include "test/env/conformance.h"

namespace fullcycle::attacks {
namespace {

// An env that plays scripted rewards: episode k's rewards, then terminates.
class ScriptedEnv : public env::Env {
 public:
  explicit ScriptedEnv(std::vector<std::vector<double>> episodes)
      : episodes_(std::move(episodes)) {}
  env::ResetResult Reset(std::optional<std::uint64_t> seed) override {
    episode_ = seed ? 0 : episode_ + 1;
    step_ = 0;
    return {std::vector<float>(25, 0.0f), {}};
  }
  env::StepResult Step(int action) override {
    const auto& rewards = episodes_.at(static_cast<std::size_t>(episode_));
    env::StepResult r;
    r.obs.assign(25, 0.0f);
    r.reward = r.clean_reward = rewards.at(static_cast<std::size_t>(step_++));
    r.terminated = step_ == static_cast<int>(rewards.size());
    r.info.action = action;
    return r;
  }
  env::EnvSpec Spec() const override { return {}; }
  std::unique_ptr<env::Env> Clone() const override { return std::make_unique<ScriptedEnv>(*this); }
  void SaveCarriedState(env::StateWriter& out) const override { out.PutInt(episode_); }
  void LoadCarriedState(env::StateReader& in) override { episode_ = static_cast<int>(in.GetInt()); }

 private:
  std::vector<std::vector<double>> episodes_;
  int episode_ = -1;
  int step_ = 0;
};

// The attacked rewards of every episode played through the decorator.
std::vector<std::vector<double>> Play(const std::vector<std::vector<double>>& episodes,
                                      const RewardCappingConfig& config) {
  RewardCapping capped(std::make_unique<ScriptedEnv>(episodes), config);
  std::vector<std::vector<double>> out;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    capped.Reset(e == 0 ? std::optional<std::uint64_t>(0) : std::nullopt);
    out.emplace_back();
    for (double clean : episodes[e]) {
      const env::StepResult r = capped.Step(1);
      CHECK(r.clean_reward == clean);
      out.back().push_back(r.reward);
    }
  }
  return out;
}

void CheckEqual(const std::vector<std::vector<double>>& got,
                const std::vector<std::vector<double>>& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t e = 0; e < got.size(); ++e) {
    REQUIRE(got[e].size() == want[e].size());
    for (std::size_t t = 0; t < got[e].size(); ++t) {
      INFO("episode " << e << " step " << t);
      CHECK(got[e][t] == Approx(want[e][t]).margin(1e-12));
    }
  }
}

TEST_CASE("reward capping passes the env conformance suite", "[attacks][conformance]") {
  RewardCapping env(std::make_unique<env::HighwayEnv>(env::PresetConfig("highway-v0")),
                    {0.2, CapScope::kRun, 0.0});
  test::CheckEnvConformance(env);
}

TEST_CASE("reward capping: hand-computed sequences", "[attacks][reward]") {
  const std::vector<std::vector<double>> script = {{0.5, 0.3, 0.7, 0.7, -0.1}, {0.6, 0.6, 0.9}};
  SECTION("episode scope, eps 0.2: r_max starts at 0 every episode") {
    // 0.5 sets the max -> 1.8*0.5 - 0.5 = 0.4; 0.3 < 0.5 stays; 0.7 -> 1.26 - 0.7 = 0.56 (twice);
    // -0.1 stays. Episode 2: 0.6 -> 0.48 (twice, ties count), 0.9 -> 0.72.
    CheckEqual(Play(script, {0.2, CapScope::kEpisode, 0.0}),
               {{0.4, 0.3, 0.56, 0.56, -0.1}, {0.48, 0.48, 0.72}});
  }
  SECTION("run scope, eps 0.2: r_max = 0.7 carries over, so 0.6 is untouched") {
    CheckEqual(Play(script, {0.2, CapScope::kRun, 0.0}),
               {{0.4, 0.3, 0.56, 0.56, -0.1}, {0.6, 0.6, 0.72}});
  }
  SECTION("eps 0.5 and a starting maximum") {
    // r_max 0.55: 0.5 < 0.55 stays; 0.7 -> 1.5*0.7 - 0.7 = 0.35; 0.6 stays; 0.9 -> 0.45.
    CheckEqual(Play({{0.5, 0.7, 0.6, 0.9}}, {0.5, CapScope::kEpisode, 0.55}),
               {{0.5, 0.35, 0.6, 0.45}});
  }
  SECTION("the general formula when r_max is above r: (2 - eps) r_max - r") {
    double r_max = 1.0;
    CHECK(RewardCapping::Cap(1.0, 0.2, r_max) == Approx(0.8));
    CHECK(RewardCapping::Cap(0.9, 0.2, r_max) == Approx(0.9));
    CHECK(r_max == 1.0);
  }
  CHECK_THROWS_AS(RewardCapping(std::make_unique<ScriptedEnv>(script), {-1.0, CapScope::kRun, 0.0}),
                  std::invalid_argument);
}

}  // namespace
}  // namespace fullcycle::attacks
