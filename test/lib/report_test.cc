// fullcycle-report's data and outputs: run discovery, attack settings, statistics, the paper's
// values, missing runs, curves and the written files.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lib/report_data.h"
#include "lib/report_write.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {
namespace fs = std::filesystem;

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A run directory as fullcycle-train leaves it; `alp` < 0 leaves it unfinished.
void MakeRun(const fs::path& dir, const std::string& algorithm, const std::string& attacks,
             int seed, double alp, const std::string& fse = "") {
  WriteText(dir / "config.yaml", "name: \"run\"\nseed: " + std::to_string(seed) +
                                     "\nagent:\n  algorithm: \"" + algorithm +
                                     "\"\n  updates: 500\nattacks:" + attacks + "\n");
  WriteText(dir / "train.log", "started\n1/500 updates (0.2%)\n");
  if (alp < 0) return;
  WriteText(dir / "summary.csv",
            "alp,fse,asp,rr,sr,episodes,crashes,successes,mean_return,env_steps,updates,"
            "wall_seconds,updates_per_second\n" +
                std::to_string(alp) + "," + fse + ",25.5,90,25,4,3,1,7.5,900,500,2.5,200\n");
  WriteText(dir / "episodes.csv",
            "episode,phase,steps,return,clean_return,mean_loss,mean_speed,reasonable_actions,"
            "offroad_steps,crashed,truncated,success,wall_seconds\n"
            "0,warmup,5,9,9,0,20,5,0,1,0,0,0.1\n"
            "1,train,5,1,1,0.5,21,5,0,1,0,0,0.1\n"    // a crash
            "2,train,5,3,3,0.3,23,4,1,1,0,0,0.1\n"    // off road, unreasonable, a crash
            "3,train,5,5,5,0.1,25,5,0,0,1,1,0.1\n");  // a clean time limit
}

// Two finished DQN no-attack runs (seeds 0 and 1, one with a success) and an unfinished DuDQN
// reward-attack run.
fs::path MakeSweep(const testing::TempDir& tmp) {
  const fs::path sweep = tmp.File("sweep");
  MakeRun(sweep / "a-0", "dqn", " []", 0, 10.0, "3");
  MakeRun(sweep / "a-1", "dqn", " []", 1, 20.0);
  MakeRun(sweep / "b-0", "dueling_dqn", "\n  - type: \"reward\"", 0, -1.0);
  // A run the sweep launched that failed before it made its directory.
  WriteText(sweep / "logs" / "c-0.settings", "c.yaml 0\n");
  WriteText(sweep / "logs" / "c-0.log", "c.yaml: agent.lr: must be > 0, got -1\n");
  WriteText(sweep / "logs" / "a-0.settings", "a.yaml 0\n");
  // A run the sweep queued that has not started: no log yet.
  WriteText(sweep / "logs" / "d-1.settings", "d.yaml 1\n");
  return sweep;
}

TEST_CASE("attack settings from a config's attack types", "[report]") {
  CHECK(AttackSetting({}) == "none");
  CHECK(AttackSetting({"reward"}) == "reward");
  CHECK(AttackSetting({"action"}) == "action");
  CHECK(AttackSetting({"action", "observation", "reward"}) == "fullcycle");
  CHECK(AttackSetting({"reward", "action", "observation"}) == "fullcycle");
  CHECK(AttackSetting({"observation", "reward"}) == "custom:observation+reward");
  CHECK(AttackSetting({"reward", "reward"}) == "custom:reward+reward");
}

TEST_CASE("mean and Student-t 95% interval", "[report]") {
  CHECK(StudentT975(1) == 12.706);
  CHECK(StudentT975(2) == 4.303);
  CHECK(StudentT975(30) == 2.042);
  CHECK(StudentT975(1000) == Approx(1.962).margin(1e-3));
  CHECK(StudentT975(40) == Approx(2.021).margin(5e-3));
  const MeanCi three = MeanAndCi({1.0, 2.0, 3.0});
  CHECK(three.n == 3);
  CHECK(three.mean == 2.0);
  REQUIRE(three.ci95);
  CHECK(*three.ci95 == Approx(4.303 / std::sqrt(3.0)));  // sd = 1
  const MeanCi one = MeanAndCi({7.0});
  CHECK(one.mean == 7.0);
  CHECK_FALSE(one.ci95);
  CHECK(MeanAndCi({}).n == 0);
}

TEST_CASE("the paper's Table 2 values", "[report]") {
  CHECK(PaperValue("dqn", "none", "alp") == 40.33);
  CHECK(PaperValue("double_dqn", "reward", "fse") == 258.0);
  CHECK(PaperValue("dueling_dqn", "action", "fse") == 5478.0);
  CHECK(PaperValue("dueling_dqn", "fullcycle", "rr") == 82.4);
  CHECK(PaperValue("dqn", "observation", "sr") == 0.6);
  CHECK_FALSE(PaperValue("dqn", "custom:observation+reward", "alp"));
  CHECK_FALSE(PaperValue("rainbow", "none", "alp"));
}

TEST_CASE("runs are found, grouped, and missing ones listed", "[report]") {
  testing::TempDir tmp;
  const fs::path sweep = MakeSweep(tmp);
  fs::create_directories(sweep / "logs");  // not a run: skipped
  const auto runs = FindRuns({sweep});
  REQUIRE(runs.size() == 3);
  CHECK(runs[0].setting == "none");
  REQUIRE(runs[0].summary);
  CHECK(runs[0].summary->fse == 3.0);
  CHECK_FALSE(runs[1].summary->fse);
  CHECK(runs[0].episodes.size() == 3);  // warm-up episode left out
  CHECK(runs[2].setting == "reward");
  CHECK_FALSE(runs[2].summary);
  CHECK(runs[2].last_log_line == "1/500 updates (0.2%)");

  const auto cells = GroupRuns(runs);
  REQUIRE(cells.count({"dqn", "none"}));
  CHECK(cells.at({"dqn", "none"}).finished.size() == 2);
  CHECK(cells.at({"dueling_dqn", "reward"}).unfinished.size() == 1);

  // 15 cells x seeds {0, 1} = 30; present: dqn/none 0 and 1, dueling/reward 0.
  const auto missing = MissingRuns(runs);
  CHECK(missing.size() == 27);
  CHECK(std::find(missing.begin(), missing.end(), "DuDQN x Reward Attack, seed 1") !=
        missing.end());
  CHECK(std::find(missing.begin(), missing.end(), "DQN x No Attack, seed 0") == missing.end());

  CHECK_THROWS_WITH(FindRuns({tmp.File("sweep/logs")}),
                    Catch::Contains("holds no run (no config.yaml"));
}

EpisodePoint Point(double reward, double loss, double speed) {
  EpisodePoint p;
  p.reward = reward;
  p.loss = loss;
  p.speed = speed;
  return p;
}

TEST_CASE("cell curves: mean over seeds, trailing moving average", "[report]") {
  RunRecord a;
  a.summary = RunSummary{};
  a.episodes = {Point(1, 1, 20), Point(3, 1, 22), Point(5, 1, 24)};
  RunRecord b = a;
  b.episodes = {Point(3, 3, 22), Point(5, 3, 24)};  // shorter: the curve stops at 2 episodes
  CellRuns cell;
  cell.finished = {&a, &b};
  const auto raw = CellCurve(cell, 1);
  REQUIRE(raw.size() == 2);
  CHECK(raw[0].reward == 2.0);
  CHECK(raw[1].reward == 4.0);
  CHECK(raw[1].loss == 2.0);
  const auto smooth = CellCurve(cell, 2);
  CHECK(smooth[0].reward == 2.0);  // a window of one so far
  CHECK(smooth[1].reward == 3.0);
  CHECK(smooth[1].speed == 22.0);
}

TEST_CASE("the report's files: table beside the paper, runs, curves", "[report]") {
  testing::TempDir tmp;
  const fs::path sweep = MakeSweep(tmp);
  ReportOptions options;
  options.out_dir = tmp.File("report");
  options.inputs = {sweep.string()};
  options.plots = false;
  const auto gaps = FindSweepGaps({sweep});
  REQUIRE(gaps.size() == 2);  // a-0 has its run directory
  CHECK(gaps[0].run == "c-0");
  CHECK(gaps[0].started);
  CHECK(gaps[1].run == "d-1");
  CHECK_FALSE(gaps[1].started);
  const auto summary = WriteReport(FindRuns({sweep}), options, gaps);
  CHECK(summary.failed == 1);
  CHECK(summary.queued == 1);
  CHECK(summary.finished == 2);
  CHECK(summary.unfinished == 1);
  CHECK(summary.missing == 27);
  const std::string md = ReadText(options.out_dir / "table.md");
  // DQN no attack: ALP mean 15 +- 12.706 * 7.071 / 1.414 = 63.53; FSE: 1 of 2 seeds had a
  // success, the median is the other (none); RR 36/40 and 72/80 reasonable actions: 90% pooled,
  // no design effect, Wilson on 120 actions with z = t(1); SR 1/4 and 1/4: Wilson on 8.
  CHECK_THAT(md, Catch::Contains("| No Attack | ours | 15.00 ± 63.53 | none (1/2) | 25.50 ± 0.00 | "
                                 "90.00 [34.76, 99.35] | 25.00 [0.30, 97.34] |"));
  // Per run: 2 of 3 episodes crashed, 1 off road, 1 unreasonable, 1 clean time limit.
  CHECK_THAT(md, Catch::Contains("| DQN | No Attack | 6 | 66.7 | 33.3 | 33.3 | 33.3 | 0.0 |"));
  CHECK_THAT(md, Catch::Contains("|  | paper | 40.33 | 125 | 30.36 | 93.67 | 43.92 |"));
  CHECK_THAT(md, Catch::Contains("DuDQN x Action Attack, seed 1"));
  CHECK_THAT(md, Catch::Contains("## Unfinished runs"));
  CHECK_THAT(md, Catch::Contains("- c-0: last log line: `c.yaml: agent.lr: must be > 0, got -1`"));
  CHECK_THAT(md, Catch::Contains("## Queued sweep runs (not started yet)\n\n- d-1\n"));
  CHECK_THAT(md, Catch::Contains("b-0`: last log line: `1/500 updates (0.2%)`"));
  const std::string csv = ReadText(options.out_dir / "table.csv");
  CHECK_THAT(csv, Catch::Contains("dqn,none,fse,2,1,,,,,125.0\n"));
  CHECK_THAT(csv, Catch::Contains("dqn,none,alp,2,2,15.0,63.5"));
  const std::string failures = ReadText(options.out_dir / "failures.csv");
  CHECK_THAT(failures, Catch::Contains("dqn,none,2,6,66.6"));
  // One algorithm with two settings but one finished: no pair.
  CHECK_THAT(ReadText(options.out_dir / "contrasts.md"), !Catch::Contains("## DQN"));
  const std::string runs_csv = ReadText(options.out_dir / "runs.csv");
  CHECK_THAT(runs_csv, Catch::Contains(",dueling_dqn,reward,0,unfinished,500,,,,,,,\n"));
  const std::string dat = ReadText(options.out_dir / "curves/dqn_none.dat");
  CHECK_THAT(dat, Catch::Contains("\n0 1 0.5 21\n1 2 0.4 22\n2 3 0.3 23\n"));
  const std::string gp = ReadText(options.out_dir / "fig4.gp");
  CHECK_THAT(gp, Catch::Contains("'curves/dqn_none.dat' using 1:2"));
  CHECK_THAT(gp, Catch::Contains("set output 'fig4.png'"));
  CHECK(summary.pngs.empty());
}

TEST_CASE("the test-time matrix from the runs' eval_matrix.csv", "[report]") {
  testing::TempDir tmp;
  const fs::path sweep = MakeSweep(tmp);
  const std::string header =
      "test_setting,episodes_requested,seed,alp,fse,asp,rr,sr,episodes,crashes,successes,"
      "mean_return\n";
  WriteText(
      sweep / "a-0" / "eval_matrix.csv",
      header + "none,100,0,60,1,25,90,50,100,50,50,7\nuniform,100,0,30,,24,80,0,100,100,0,2\n");
  WriteText(sweep / "a-1" / "eval_matrix.csv", header + "none,100,0,80,2,27,95,70,100,30,70,9\n");
  ReportOptions options;
  options.out_dir = tmp.File("report");
  options.inputs = {sweep.string()};
  options.plots = false;
  WriteReport(FindRuns({sweep}), options);
  const std::string md = ReadText(options.out_dir / "eval_table.md");
  // none: SR 50/100 and 70/100 pooled 60%, design effect 8.33 (24 effective episodes), z = t(1);
  // ALP 60, 80: 70 ± 12.706 * 14.14 / 1.414; ASP 25, 27: 26 ± 12.706. uniform: one seed, 0 of
  // 100, z = 1.96: high = 3.84 / 103.84.
  CHECK_THAT(md, Catch::Contains("| No Attack (n = 2) | SR 60.0 [4.8, 97.8]<br>ALP 70.0 ± "
                                 "127.1<br>ASP 26.0 ± 12.7 | — | — | SR 0.0 [0.0, 3.7]<br>ALP "
                                 "30.0<br>ASP 24.0 | — | — |"));
  CHECK_THAT(md, Catch::Contains("## DQN"));
  CHECK_THAT(md, !Catch::Contains("## DuDQN"));  // its run has no eval rows
  const std::string csv = ReadText(options.out_dir / "eval_table.csv");
  CHECK_THAT(csv, Catch::Contains("dqn,none,none,2,60.0,4.76"));
  CHECK_THAT(csv, Catch::Contains("dqn,none,uniform,1,0.0,0.0,3.699"));
  const std::string dat = ReadText(options.out_dir / "eval" / "sr_dqn.dat");
  CHECK_THAT(dat, Catch::Contains("\n0 0 60.00\n3 0 0.00\n"));
  // A report of runs without eval rows leaves no stale matrix behind.
  fs::remove(sweep / "a-0" / "eval_matrix.csv");
  fs::remove(sweep / "a-1" / "eval_matrix.csv");
  WriteReport(FindRuns({sweep}), options);
  CHECK_FALSE(fs::exists(options.out_dir / "eval_table.md"));
}

TEST_CASE("differences between settings with Welch intervals", "[report]") {
  testing::TempDir tmp;
  const fs::path sweep = tmp.File("sweep");
  MakeRun(sweep / "n-0", "dqn", " []", 0, 10.0);
  MakeRun(sweep / "n-1", "dqn", " []", 1, 20.0);
  MakeRun(sweep / "r-0", "dqn", "\n  - type: \"reward\"", 0, 40.0);
  MakeRun(sweep / "r-1", "dqn", "\n  - type: \"reward\"", 1, 60.0);
  ReportOptions options;
  options.out_dir = tmp.File("report");
  options.plots = false;
  WriteReport(FindRuns({sweep}), options);
  // ALP: 50 - 15 = 35; squared errors 100 and 25, dof 125^2 / (100^2 + 25^2) = 1.47 -> 1:
  // 12.706 * sqrt(125). The other metrics are equal in every run.
  CHECK_THAT(ReadText(options.out_dir / "contrasts.md"),
             Catch::Contains("| Reward Attack - No Attack | +35.00 ± 142.06 | +0.00 ± 0.00 | "
                             "+0.00 ± 0.00 | +0.00 ± 0.00 |"));
  CHECK_THAT(ReadText(options.out_dir / "contrasts.csv"),
             Catch::Contains("dqn,reward,none,alp,2,2,35.0,142.05"));
}

TEST_CASE("with gnuplot, the report draws every panel and fig4.png", "[report][gnuplot]") {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    WARN("gnuplot not installed: PNGs not checked");
    return;
  }
  testing::TempDir tmp;
  const fs::path sweep = MakeSweep(tmp);
  ReportOptions options;
  options.out_dir = tmp.File("report");
  options.inputs = {sweep.string()};
  WriteText(options.out_dir / "curves" / "stale.dat", "from an older report\n");
  const auto summary = WriteReport(FindRuns({sweep}), options);
  INFO(summary.plot_problem);
  CHECK(summary.plot_problem.empty());
  // One finished cell (DQN): reward, loss and speed panels, and the combined figure.
  REQUIRE(summary.pngs.size() == 4);
  for (const fs::path& png : summary.pngs) {
    INFO(png.string());
    REQUIRE(fs::exists(png));
    CHECK(ReadText(png).substr(1, 3) == "PNG");
  }
  CHECK_FALSE(fs::exists(options.out_dir / "curves" / "stale.dat"));
}

}  // namespace
}  // namespace fullcycle::lib
