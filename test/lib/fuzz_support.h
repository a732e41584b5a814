// Test helpers of the fuzz tests: seeded draws, a watchdog that ends a hung case by name, a
// bounded run of a built program, and the shape of a one-line error message.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <typeinfo>
#include <utility>
#include <vector>

#include "run_binary.h"
#include "temp_dir.h"

namespace fullcycle::lib::testing {

// Deterministic draws from a fixed seed (the engine's raw bits only, so that every standard
// library derives the same cases).
class FuzzRandom {
 public:
  explicit FuzzRandom(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t Bits() { return engine_(); }
  // Uniform in [0, n); 0 when n is 0.
  std::size_t Below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(engine_() % n); }
  bool Percent(std::size_t percent) { return Below(100) < percent; }
  template <typename T>
  const T& Pick(const std::vector<T>& items) {
    return items[Below(items.size())];
  }

 private:
  std::mt19937_64 engine_;
};

// Aborts the process, naming the case, once a case has run longer than `limit`: a hang ends the
// test with the case that hung instead of at CTest's timeout.
class Watchdog {
 public:
  explicit Watchdog(std::chrono::seconds limit) : limit_(limit), thread_([this] { Watch(); }) {}
  ~Watchdog() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void Start(const std::string& name) {
    const std::lock_guard<std::mutex> lock(mutex_);
    name_ = name;
    started_ = std::chrono::steady_clock::now();
    active_ = true;
  }
  void Stop() {
    const std::lock_guard<std::mutex> lock(mutex_);
    active_ = false;
  }

 private:
  void Watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!done_) {
      wake_.wait_for(lock, std::chrono::milliseconds(200));
      if (active_ && std::chrono::steady_clock::now() - started_ > limit_) {
        std::fprintf(stderr, "fuzz case hung (over %llds): %s\n",
                     static_cast<long long>(limit_.count()), name_.c_str());
        std::abort();
      }
    }
  }

  std::chrono::seconds limit_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string name_;
  std::chrono::steady_clock::time_point started_;
  bool active_ = false;
  bool done_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

// Seconds since `start`.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs `binary` with `args` under `timeout` (killed after `seconds`; exit code 124 or 137 then).
inline RunResult RunBounded(const std::string& binary, const TempDir& dir,
                            const std::vector<std::string>& args, int seconds) {
  std::vector<std::string> bounded = {"-s", "KILL", std::to_string(seconds), binary};
  bounded.insert(bounded.end(), args.begin(), args.end());
  return RunBinary("timeout", dir, bounded);
}

// What one fuzz case did: loaded, or failed with the one-line `error`; `failure` says what
// went wrong ("" if nothing).
struct FuzzOutcome {
  bool loaded = false;
  std::string error;
  std::string failure;
  double seconds = 0.0;
};

// Runs `load` (returning "" or what went wrong after loading): an `Error` is checked by
// `check` (returning "" or what is wrong with its message); any other exception, or more than
// `max_seconds`, is a failure.
template <typename Error, typename Load, typename Check>
FuzzOutcome RunFuzzCase(Load load, Check check, double max_seconds) {
  FuzzOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  try {
    outcome.failure = load();
    outcome.loaded = true;
  } catch (const Error& error) {
    outcome.error = error.what();
    outcome.failure = check(outcome.error);
  } catch (const std::exception& error) {
    outcome.failure =
        std::string("threw another exception: ") + typeid(error).name() + ": " + error.what();
  } catch (...) {
    outcome.failure = "threw a non-exception";
  }
  outcome.seconds = SecondsSince(start);
  if (outcome.failure.empty() && outcome.seconds > max_seconds) {
    outcome.failure = "took " + std::to_string(outcome.seconds) + " s";
  }
  return outcome;
}

// The cases of a fuzzer and their outcomes, made once for all the test cases of a file.
template <typename Case>
struct FuzzRun {
  TempDir dir;
  std::vector<Case> cases;
  std::vector<FuzzOutcome> outcomes;
};

// Draws `count` cases from `fuzzer` (a Next() that returns a Case with `kind` and `file`) and
// runs each through `run_case` under a watchdog of 60 s that names a hung case.
template <typename Case, typename Fuzzer, typename RunCase>
void RunAllCases(FuzzRun<Case>& run, Fuzzer& fuzzer, int count, RunCase run_case) {
  Watchdog watchdog(std::chrono::seconds(60));
  for (int i = 0; i < count; ++i) {
    run.cases.push_back(fuzzer.Next());
    watchdog.Start(run.cases.back().kind + " (" + run.cases.back().file + ")");
    run.outcomes.push_back(run_case(run.cases.back()));
    watchdog.Stop();
  }
}

// The cases of a test file and their outcomes, derived on first use and shared by its tests:
// `count` cases from a Fuzzer(<temp dir>/<subdir>, seed), each run by `run_case`.
template <typename Fuzzer, typename RunCase>
auto& DeriveOnce(const char* subdir, std::uint64_t seed, int count, RunCase run_case) {
  using Case = decltype(std::declval<Fuzzer&>().Next());
  static FuzzRun<Case> run;
  static const bool ready = [&] {
    Fuzzer fuzzer(run.dir.File(subdir), seed);
    RunAllCases(run, fuzzer, count, run_case);
    return true;
  }();
  (void)ready;
  return run;
}

// What the outcomes of a run add up to: how many cases loaded, the slowest case, and the failures
// (the first five of each kind, the text before its ':'), each with its case.
struct OutcomeSummary {
  std::size_t loaded = 0;
  double slowest = 0.0;
  std::vector<std::string> failures;
};

template <typename Case>
OutcomeSummary SummariseOutcomes(const FuzzRun<Case>& run) {
  OutcomeSummary summary;
  std::map<std::string, int> kinds;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    const FuzzOutcome& o = run.outcomes[i];
    summary.loaded += o.loaded ? 1 : 0;
    summary.slowest = std::max(summary.slowest, o.seconds);
    if (o.failure.empty() || kinds[o.failure.substr(0, o.failure.find(':'))]++ >= 5) continue;
    summary.failures.push_back("case " + std::to_string(i) + ": " + run.cases[i].kind +
                               "\n  file: " + run.cases[i].file + "\n  error: " + o.error +
                               "\n  failure: " + o.failure);
  }
  return summary;
}

// The number of '\n' in `text`.
inline std::size_t NewlineCount(const std::string& text) {
  std::size_t count = 0;
  for (const char c : text) count += c == '\n' ? 1 : 0;
  return count;
}

}  // namespace fullcycle::lib::testing
