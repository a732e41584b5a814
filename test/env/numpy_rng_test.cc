// NumPy SeedSequence / PCG64 / Generator draws, checked against NumPy's recorded states.
#include "env/numpy_rng.h"

#include <catch2/catch.hpp>

#include "test/env/golden_records.h"

namespace fullcycle::env {
namespace {

TEST_CASE("PCG64 seeded through SeedSequence matches NumPy", "[rng]") {
  // np.random.PCG64(0).state
  NumpyRng rng(0);
  CHECK(Uint128ToString(rng.state().state) == "35399562948360463058890781895381311971");
  CHECK(Uint128ToString(rng.state().inc) == "87136372517582989555478159403783844777");
  CHECK_FALSE(rng.state().has_uint32);
  // np.random.default_rng(0).random()
  CHECK(rng.NextDouble() == 0.6369616873214543);
}

TEST_CASE("uniform is low + (high - low) * double", "[rng]") {
  NumpyRng a(5);
  NumpyRng b(5);
  const double u = a.NextDouble();
  CHECK(b.Uniform(21.0, 24.0) == 21.0 + 3.0 * u);
}

TEST_CASE("32-bit draws are buffered: one 64-bit output serves two, low half first", "[rng]") {
  NumpyRng a(11);
  NumpyRng b(11);
  const std::uint64_t whole = a.NextUint64();
  CHECK(b.NextUint32() == static_cast<std::uint32_t>(whole));
  CHECK(b.state().has_uint32);
  // A 64-bit (double) request neither uses nor clears the buffered half.
  const std::uint64_t next = a.NextUint64();
  CHECK(b.NextDouble() == static_cast<double>(next >> 11) * (1.0 / 9007199254740992.0));
  CHECK(b.state().has_uint32);
  CHECK(b.NextUint32() == static_cast<std::uint32_t>(whole >> 32));
  CHECK_FALSE(b.state().has_uint32);
}

TEST_CASE("integers(0, n) uses Lemire on 32-bit draws and draws nothing for n == 1", "[rng]") {
  NumpyRng a(3);
  const NumpyRngState before = a.state();
  CHECK(a.Integers(1) == 0);
  CHECK(a.state() == before);
  NumpyRng b(3);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t u = a.NextUint32();
    const std::int64_t expected = static_cast<std::int64_t>((std::uint64_t{u} * 5) >> 32);
    // Rejection happens only for the lowest (2^32 mod 5) products; none here by construction.
    if (static_cast<std::uint32_t>(std::uint64_t{u} * 5) < (0x100000000ULL % 5)) break;
    CHECK(b.Integers(5) == expected);
  }
  CHECK_THROWS(b.Integers(0));
}

TEST_CASE("128-bit decimal round trip", "[rng]") {
  const Uint128 big = (static_cast<Uint128>(0x2360ED051FC65DA4ULL) << 64) | 0x4385DF649FCCF645ULL;
  CHECK(Uint128FromString(Uint128ToString(big)) == big);
  CHECK(Uint128ToString(0) == "0");
  CHECK_THROWS(Uint128FromString("12a"));
  CHECK_THROWS(Uint128FromString(""));
}

// The draws of one highway-env reset: ego lane (unless fixed), ego jitter, then per traffic car
// lane, speed, jitter and IDM exponent.
void DrawReset(NumpyRng& rng, int lanes, int vehicles, bool ego_lane_drawn) {
  if (ego_lane_drawn) rng.Integers(lanes);
  rng.Uniform(0.9, 1.1);
  for (int k = 0; k < vehicles; ++k) {
    rng.Integers(lanes);
    rng.Uniform(21.0, 24.0);
    rng.Uniform(0.9, 1.1);
    rng.Uniform(3.5, 4.5);
  }
}

TEST_CASE("the reset draw pattern reproduces every recorded rng_state_after_reset", "[rng]") {
  int checked = 0;
  for (const auto& path : test::GoldenFiles()) {
    const auto records = test::ReadJsonLines(path);
    const auto& replay = records.front()["replay"];
    const auto& env = replay["env"];
    NumpyRng rng(replay["seed"].get<std::uint64_t>());
    for (const auto& record : records) {
      if (record["type"].get<std::string>() != "reset") continue;
      DrawReset(rng, env["lanes_count"].get<int>(), env["vehicles_count"].get<int>(),
                env["initial_lane_id"].is_null());
      const auto& expected = record["rng_state_after_reset"];
      INFO(path << " episode " << record["episode"]);
      CHECK(Uint128ToString(rng.state().state) == expected["state"]["state"].get<std::string>());
      CHECK(Uint128ToString(rng.state().inc) == expected["state"]["inc"].get<std::string>());
      CHECK(rng.state().has_uint32 == (expected["has_uint32"].get<int>() != 0));
      CHECK(std::to_string(rng.state().uinteger) == expected["uinteger"].get<std::string>());
      ++checked;
    }
  }
  CHECK(checked >= 24);
}

}  // namespace
}  // namespace fullcycle::env
