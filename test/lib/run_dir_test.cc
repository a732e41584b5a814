// The run directory's pieces: checkpoint names and their order, pruning, the resume's config
// comparison, and the truncation of episodes.csv to a checkpoint's row count.
#include "lib/run_dir.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& path, const std::string& text = "") { std::ofstream(path) << text; }

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_CASE("checkpoints are listed newest first by episode; others are ignored", "[run_dir]") {
  testing::TempDir tmp;
  const RunDir dir{tmp.File("run")};
  fs::create_directories(dir.Checkpoints());
  for (const auto& [updates, episodes] : {std::pair{900, 95}, {0, 7}, {1000, 120}, {0, 12}}) {
    Touch(CheckpointPath(dir, updates, episodes));
  }
  for (const char* other : {"update_5_episode_.pt", "update_x_episode_3.pt",
                            "update_1_episode_2.pt.tmp", "model.pt", "update_1_episode_2.ptx"}) {
    Touch(dir.Checkpoints() / other);
  }
  const auto files = ListCheckpoints(dir);
  REQUIRE(files.size() == 4);
  CHECK(files[0].episodes == 120);
  CHECK(files[0].updates == 1000);
  CHECK(files[1].episodes == 95);
  CHECK(files[3].episodes == 7);
  CHECK(files[3].path == CheckpointPath(dir, 0, 7));

  PruneCheckpoints(dir, 2);
  const auto kept = ListCheckpoints(dir);
  REQUIRE(kept.size() == 2);
  CHECK(kept[1].episodes == 95);
  CHECK(fs::exists(dir.Checkpoints() / "model.pt"));  // not a checkpoint name: left alone
  PruneCheckpoints(dir, 0);                           // 0 keeps all
  CHECK(ListCheckpoints(dir).size() == 2);
}

TEST_CASE("the first differing key of two resolved configs is named", "[run_dir]") {
  const Json saved = Json::parse(R"({"seed": 0, "agent": {"lr": 0.001, "updates": 10},
                                     "run": {"checkpoint_every": 5, "success_rule": "paper"}})");
  Json current = saved;
  CHECK_FALSE(FirstConfigDifference(saved, current));
  current["run"]["checkpoint_every"] = 7;  // the cadence may change
  CHECK_FALSE(FirstConfigDifference(saved, current));
  current["agent"]["lr"] = 0.002;
  CHECK(FirstConfigDifference(saved, current) == "agent.lr (saved 0.001, now 0.002)");
  current = saved;
  current["agent"].erase("updates");
  CHECK(FirstConfigDifference(saved, current) == "agent.updates (removed)");
  current = saved;
  current["attacks"] = Json::array();
  CHECK(FirstConfigDifference(saved, current) == "attacks (not in the saved config)");
  current = saved;
  current["seed"] = 3;
  CHECK(FirstConfigDifference(saved, current) == "seed (saved 0, now 3)");
}

TEST_CASE("episodes.csv is cut back to a checkpoint's rows", "[run_dir]") {
  testing::TempDir tmp;
  const fs::path csv = tmp.File("episodes.csv");
  Touch(csv, "a,b\n1,x\n2,\"y\nz\"\n3,w\n4,cut sh");
  CHECK(TruncateCsvRows(csv, 2));
  CHECK(Read(csv) == "a,b\n1,x\n2,\"y\nz\"\n");  // a quoted line break stays inside its row
  CHECK(TruncateCsvRows(csv, 2));                // idempotent
  CHECK_FALSE(TruncateCsvRows(csv, 3));          // fewer rows than asked for
  Touch(csv, "a,b\n1,x\n2,y");                   // the last row cut short
  CHECK_FALSE(TruncateCsvRows(csv, 2));
  CHECK(TruncateCsvRows(csv, 1));
  CHECK(Read(csv) == "a,b\n1,x\n");
  CHECK(TruncateCsvRows(csv, 0));
  CHECK(Read(csv) == "a,b\n");
  CHECK_FALSE(TruncateCsvRows(tmp.File("missing.csv"), 0));
}

}  // namespace
}  // namespace fullcycle::lib
