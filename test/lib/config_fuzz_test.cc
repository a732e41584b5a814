// The config loader under fuzzing: 2,400 configs derived from the shipped ones (configs/, its
// variants/ and parts/, as written and fully resolved) by a seeded generator: deleted and unknown
// keys, swapped types, empty, odd and boundary values, wrong list lengths, broken YAML, binary
// garbage, include cycles and missing includes, bad --set overrides. Each either loads, and
// then everything fullcycle-train builds before its first step builds and takes a reset and a
// step, or throws ConfigError in one line naming the file and the key path (the line and column
// for broken YAML), each within a time bound. A sample of them runs through fullcycle-train.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "agents/learner.h"
#include "env/highway_env.h"
#include "fuzz_support.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"
#include "run_binary.h"
#include "temp_dir.h"
#include "test/agents/torch_catch.h"  // after the torch headers: Catch2's CHECK, not glog's

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFuzzSeed = 0x46554a5a;  // "FUZZ"
constexpr int kCases = 2400;
constexpr double kCaseSeconds = 2.0;  // load, build, reset and step of one case
constexpr int kBinaryFailures = 30;   // failing cases run through fullcycle-train
constexpr int kBinaryPasses = 2;      // loading cases run through it with a tiny budget

// One derived config and what its error must name.
struct FuzzCase {
  std::string kind;                    // how it was derived, for messages
  std::string file;                    // the config file to load
  std::string names_file;              // the file an error must name (or its path's start)
  std::string exact_path;              // when set, the key path an error must name
  std::vector<std::string> overrides;  // --set assignments
};

// A shipped config as a starting point: written into `dir` so that its includes resolve.
struct Seed {
  fs::path dir;
  std::string stem;
  std::string text;
};

// Where a value sits in a YAML tree: its holder and the loader's key path to it.
struct Site {
  YAML::Node holder;  // the mapping or list that holds the value
  std::string key;    // when the holder is a mapping
  std::size_t index = 0;
  std::string path;  // e.g. env.observation.features[1]
  YAML::Node value;
};

void CollectSites(const YAML::Node& node, const std::string& path, std::vector<Site>& out) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      out.push_back({node, key, 0, child, entry.second});
      CollectSites(entry.second, child, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string child = path + "[" + std::to_string(i) + "]";
      out.push_back({node, "", i, child, node[i]});
      CollectSites(node[i], child, out);
    }
  }
}

void Replace(Site& site, const YAML::Node& value) {
  if (site.holder.IsMap()) {
    site.holder[site.key] = value;
  } else {
    site.holder[site.index] = value;
  }
}

void Remove(Site& site) {
  if (site.holder.IsMap()) {
    site.holder.remove(site.key);
  } else {
    site.holder.remove(site.index);
  }
}

YAML::Node Scalar(const std::string& text) { return YAML::Node(text); }

YAML::Node Parse(const std::string& yaml) { return YAML::Load(yaml); }

// Values that stress the scalar readers: signs, zero, huge, tiny, integer edges, NaN and
// infinities in YAML's and other spellings, booleans, nulls, empty, non-ASCII and YAML syntax.
const std::vector<std::string>& OddScalars() {
  static const std::vector<std::string> values = {"-1",
                                                  "0",
                                                  "1",
                                                  "-0",
                                                  "0.5",
                                                  "-0.5",
                                                  "2",
                                                  "1e300",
                                                  "-1e300",
                                                  "1e-300",
                                                  "1e400",
                                                  "9223372036854775807",
                                                  "9223372036854775808",
                                                  "-9223372036854775809",
                                                  "18446744073709551615",
                                                  "18446744073709551616",
                                                  "2147483647",
                                                  "2147483648",
                                                  "-2147483649",
                                                  ".nan",
                                                  ".NaN",
                                                  ".inf",
                                                  "-.inf",
                                                  "+.inf",
                                                  "nan",
                                                  "inf",
                                                  "NaN",
                                                  "0x10",
                                                  "0o17",
                                                  "1_000",
                                                  "1e",
                                                  "--1",
                                                  "+",
                                                  "true",
                                                  "false",
                                                  "yes",
                                                  "off",
                                                  "null",
                                                  "~",
                                                  "",
                                                  " ",
                                                  "é",
                                                  "日本語",
                                                  "🚗",
                                                  "ключ",
                                                  "\t",
                                                  "a\nb",
                                                  "\r",
                                                  "a: b",
                                                  "- x",
                                                  "[",
                                                  "{",
                                                  "&a",
                                                  "!!str",
                                                  "%",
                                                  "@",
                                                  "`",
                                                  "#",
                                                  "\\",
                                                  "\"",
                                                  "'",
                                                  std::string("x\0y", 3),
                                                  "\x7f",
                                                  std::string(3000, 'w'),
                                                  "highway-v0",
                                                  "dqn",
                                                  "sorted",
                                                  "Kinematics",
                                                  "reward"};
  return values;
}

// Integers at and just past the documented bounds, and beyond any.
const std::vector<std::string>& BoundaryIntegers() {
  static const std::vector<std::string> values = {
      "1000", "1001",  "100",    "101",      "4096",     "4097",          "8",
      "9",    "86400", "86401",  "10000000", "10000001", "1000000000000", "1000000000001",
      "50",   "51",    "100000", "2000",     "1024",     "16384"};
  return values;
}

// Keys that are valid nowhere (so the error must name exactly them).
const std::vector<std::string>& UnknownKeys() {
  static const std::vector<std::string> keys = {
      "foo",  "Lanes_count", "vehicles count", "é",         "日本", "ключ", "x.y",
      "a\nb", "lr ",         "TYPE",           "defaults_", "0"};
  return keys;
}

// Whole files that are not configs: empty, comments, other YAML shapes, broken syntax, deep
// nesting, recursive and exponential aliases, several documents, a byte-order mark.
std::vector<std::string> OddDocuments() {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  char previous = 'a';
  for (char c = 'b'; c <= 'j'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) bomb += std::string(i ? ", " : "") + "*" + previous;
    bomb += "]\n";
    previous = c;
  }
  std::string deep_map = "env:\n";
  for (int i = 1; i < 400; ++i) deep_map += std::string(2 * i, ' ') + "k:\n";
  return {"",
          "\n\n# only a comment\n",
          "~\n",
          "- env\n- agent\n",
          "just a scalar\n",
          "42\n",
          "[1, 2\n",
          "{env: 1\n",
          "env:\n\tlanes_count: 3\n",
          "env: {lanes_count: 3}}\n",
          "env:\n  lanes_count: 3\n lanes_count: 4\n",
          "env: " + std::string(5000, '['),
          "env: " + std::string(1500, '[') + std::string(1500, ']'),
          "env: " + std::string(1500, '{'),
          deep_map,
          bomb,
          bomb + "env: {reward_speed_range: *j}\n",
          "env: &e {observation: *e}\n",
          "agent: &a {network: *a}\n",
          "env: *undefined\n",
          "env: {lanes_count: 3}\n---\nagent: {lr: 2}\n",
          "---\n---\n",
          "\xef\xbb\xbfseed: 1\n",
          "seed: 1\r\nname: crlf\r\n",
          "? [env, agent]\n: 1\n",
          "env:\n  ? {a: 1}\n  : 2\n",
          "~: 1\n",
          "env:\n  ~: 1\n",
          "env:\n  lanes_count: 3\n  lanes_count: 4\n",
          "seed: 1\nseed: 2\n",
          "attacks:\n  - {type: action}\n  - {type: action, type: reward}\n",
          "name: !!binary aGVsbG8=\n",
          "seed: !custom 5\n",
          "env: !!map {lanes_count: 3}\n",
          "env:\n  lanes_count: |\n    3\n",
          "env:\n  lanes_count: >-\n    3\n",
          "name: \"\\u0000\"\n",
          "name: \"\\n\"\n",
          "name: ..\n",
          "name: a/b\n",
          "name: \"\"\n",
          "name: " + std::string(400, 'n') + "\n",
          "%YAML 1.1\n---\nseed: 1\n",
          "%TAG ! tag:x,2000:\n---\nseed: !a 1\n"};
}

// Derives the cases: tree mutations of the parsed seeds, text mutations, include graphs and
// overrides, from one seeded random source.
class ConfigFuzzer {
 public:
  ConfigFuzzer(const fs::path& root, std::uint64_t seed) : root_(root), random_(seed) {
    fs::create_directories(root_);
    fs::copy(FULLCYCLE_CONFIGS_DIR, root_ / "configs", fs::copy_options::recursive);
    AddSeeds(root_ / "configs");
    AddSeeds(root_ / "configs" / "variants");
    AddSeeds(root_ / "configs" / "parts");
  }

  const std::vector<Seed>& seeds() const { return seeds_; }

  FuzzCase Next() {
    const std::size_t roll = random_.Below(100);
    if (roll < 58) return TreeCase(1);
    if (roll < 66) return TreeCase(2 + random_.Below(3));
    if (roll < 84) return TextCase();
    if (roll < 94) return IncludeCase();
    return OverrideCase();
  }

 private:
  // Each shipped config as written and fully resolved (every key present, no includes).
  void AddSeeds(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      seeds_.push_back({dir, file.stem().string(), testing::ReadText(file.string())});
      const ExperimentConfig config = LoadExperimentConfig(file);
      seeds_.push_back(
          {dir, file.stem().string() + "_resolved", JsonToYamlText(ExperimentToJson(config))});
    }
  }

  std::string NewFile(const fs::path& dir, const std::string& stem, const std::string& text) {
    const fs::path path = dir / ("fuzz" + std::to_string(counter_++) + "_" + stem + ".yaml");
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }

  FuzzCase Make(std::string kind, const std::string& file) {
    return {std::move(kind), file, file, "", {}};
  }

  // One value of each type that differs from `value`'s.
  YAML::Node OtherType(const YAML::Node& value) {
    if (value.IsMap()) return random_.Percent(50) ? Parse("[1, 2]") : Scalar("x");
    if (value.IsSequence()) return random_.Percent(50) ? Parse("{a: 1}") : Scalar("3");
    return random_.Percent(50) ? Parse("{a: 1}") : Parse("[1]");
  }

  YAML::Node EmptyValue() {
    switch (random_.Below(4)) {
      case 0:
        return YAML::Node(YAML::NodeType::Null);
      case 1:
        return Scalar("");
      case 2:
        return YAML::Node(YAML::NodeType::Sequence);
      default:
        return YAML::Node(YAML::NodeType::Map);
    }
  }

  // A list of another length than `list`'s.
  YAML::Node Resized(const YAML::Node& list) {
    YAML::Node out(YAML::NodeType::Sequence);
    const std::size_t size = list.size();
    switch (random_.Below(4)) {
      case 0:  // one shorter
        for (std::size_t i = 0; i + 1 < size; ++i) out.push_back(YAML::Clone(list[i]));
        break;
      case 1:  // one longer
        for (std::size_t i = 0; i < size; ++i) out.push_back(YAML::Clone(list[i]));
        out.push_back(size > 0 ? YAML::Clone(list[size - 1]) : Scalar("1"));
        break;
      case 2:  // much longer
        for (int i = 0; i < 40; ++i) {
          out.push_back(size > 0 ? YAML::Clone(list[static_cast<std::size_t>(i) % size])
                                 : Scalar("1"));
        }
        break;
      default:  // nested
        out.push_back(YAML::Clone(list));
        break;
    }
    return out;
  }

  // One mutation of `tree`; returns the path an error must name, or "" when any may follow.
  std::string Mutate(YAML::Node& tree, std::string& kind) {
    std::vector<Site> sites;
    CollectSites(tree, "", sites);
    if (sites.empty()) {
      tree["seed"] = Scalar(random_.Pick(OddScalars()));
      kind += " odd seed";
      return "";
    }
    Site site = random_.Pick(sites);
    switch (random_.Below(8)) {
      case 0:
        kind += " delete " + site.path;
        Remove(site);
        return "";
      case 1: {
        std::vector<Site> maps;
        for (const Site& s : sites) {
          if (s.value.IsMap()) maps.push_back(s);
        }
        const std::string key = random_.Pick(UnknownKeys());
        if (maps.empty() || random_.Percent(15)) {
          kind += " unknown top-level key";
          tree[key] = Scalar("1");
          return key;
        }
        Site holder = random_.Pick(maps);
        holder.value[key] = Scalar("1");
        kind += " unknown key in " + holder.path;
        return holder.path + "." + key;
      }
      case 2:
        kind += " swap type of " + site.path;
        Replace(site, OtherType(site.value));
        return site.path;
      case 3:
        kind += " empty " + site.path;
        Replace(site, EmptyValue());
        return "";
      case 4:
      case 5: {
        const std::string& value = random_.Pick(OddScalars());
        kind += " odd value at " + site.path;
        Replace(site, Scalar(value));
        return "";
      }
      case 6: {
        kind += " boundary value at " + site.path;
        Replace(site, Scalar(random_.Pick(BoundaryIntegers())));
        return "";
      }
      default: {
        std::vector<Site> lists;
        for (const Site& s : sites) {
          if (s.value.IsSequence()) lists.push_back(s);
        }
        if (lists.empty()) return Mutate(tree, kind);
        Site list = random_.Pick(lists);
        kind += " resize " + list.path;
        Replace(list, Resized(list.value));
        return "";
      }
    }
  }

  FuzzCase TreeCase(std::size_t mutations) {
    const Seed& seed = random_.Pick(seeds_);
    YAML::Node tree = Parse(seed.text);
    std::string kind = seed.stem + ":";
    std::string exact;
    for (std::size_t i = 0; i < mutations; ++i) exact = Mutate(tree, kind);
    YAML::Emitter out;
    out << tree;
    FuzzCase c = Make(kind, NewFile(seed.dir, seed.stem, std::string(out.c_str()) + "\n"));
    if (mutations == 1) c.exact_path = exact;
    return c;
  }

  std::string RandomBytes(std::size_t size) {
    std::string bytes(size, '\0');
    for (char& b : bytes) b = static_cast<char>(random_.Bits() & 0xff);
    return bytes;
  }

  FuzzCase TextCase() {
    const Seed& seed = random_.Pick(seeds_);
    std::string text = seed.text;
    std::string kind = seed.stem + ":";
    const auto at = [&] { return random_.Below(text.size() + 1); };
    switch (random_.Below(6)) {
      case 0:
        text.resize(at());
        kind += " truncated";
        break;
      case 1: {
        static const std::string specials = "[]{}:,-?&*!|>'\"%@`#\t\n \\\r\x01\xff";
        for (std::size_t i = 0, n = 1 + random_.Below(3); i < n; ++i) {
          text.insert(at(), 1, specials[random_.Below(specials.size())]);
        }
        kind += " special characters inserted";
        break;
      }
      case 2:
        for (std::size_t i = 0, n = 1 + random_.Below(3); i < n && !text.empty(); ++i) {
          text.erase(random_.Below(text.size()), 1);
        }
        kind += " characters deleted";
        break;
      case 3:
        for (std::size_t i = 0, n = 1 + random_.Below(8); i < n && !text.empty(); ++i) {
          text[random_.Below(text.size())] ^= static_cast<char>(1 + random_.Below(255));
        }
        kind += " bytes flipped";
        break;
      case 4:
        text = (random_.Percent(30) ? "env:\n  " : "") + RandomBytes(random_.Below(3000));
        kind += " binary garbage";
        break;
      default: {
        const std::vector<std::string> documents = OddDocuments();
        const std::size_t index = odd_document_++ % documents.size();
        text = documents[index];
        kind += " odd document " + std::to_string(index);
        break;
      }
    }
    return Make(kind, NewFile(seed.dir, seed.stem, text));
  }

  // Include graphs: cycles (self, two, three files, a repeated self), missing and unreadable
  // files, a directory, fan-out, included files that are broken or not configs.
  FuzzCase IncludeCase() {
    const Seed& seed = seeds_[2 * random_.Below(seeds_.size() / 2)];  // a file as written
    const fs::path dir = seed.dir;
    const std::string id = std::to_string(counter_++);
    const auto name = [&](const std::string& part) { return "inc" + id + "_" + part + ".yaml"; };
    const auto write = [&](const std::string& file, const std::string& text) {
      std::ofstream((dir / file).string(), std::ios::binary) << text;
      return (dir / file).string();
    };
    // A case whose error may name any file of its include graph (where the cycle closes).
    const auto graph = [&](const std::string& kind, const std::string& file) {
      FuzzCase c = Make(kind, file);
      c.names_file = (dir / ("inc" + id + "_")).string();
      return c;
    };
    const std::string body = "seed: 1\n";
    const std::string key = random_.Percent(80) ? "defaults" : "base";
    switch (random_.Below(12)) {
      case 0: {
        const std::string a = name("self");
        return graph("include: self cycle", write(a, key + ": " + a + "\n" + body));
      }
      case 1: {
        const std::string a = name("a"), b = name("b");
        write(b, "defaults: " + a + "\n" + body);
        return graph("include: two-file cycle", write(a, key + ": " + b + "\n" + body));
      }
      case 2: {
        const std::string a = name("a"), b = name("b"), c = name("c");
        write(b, "defaults: " + c + "\n");
        write(c, "defaults: [" + seed.stem + ".yaml, " + a + "]\n");
        return graph("include: three-file cycle", write(a, key + ": " + b + "\n" + body));
      }
      case 3: {
        const std::string a = name("fan");
        return graph("include: repeated self",
                     write(a, key + ": [" + a + ", " + a + ", " + a + ", " + a + "]\n"));
      }
      case 4: {
        // A chain of files, each including the next one four times: no cycle, but 4^12 loads
        // unless the loader bounds them.
        for (int level = 0; level < 12; ++level) {
          const std::string next = name("d" + std::to_string(level + 1));
          write(name("d" + std::to_string(level)),
                "defaults: [" + next + ", " + next + ", " + next + ", " + next + "]\n");
        }
        write(name("d12"), body);
        return graph("include: fan-out chain", write(name("top"), key + ": " + name("d0") + "\n"));
      }
      case 5:
        return Make("include: missing file",
                    write(name("top"), key + ": [" + seed.stem + ".yaml, nowhere.yaml]\n"));
      case 6: {
        static const std::vector<std::string> targets = {"\".\"",
                                                         "\"\"",
                                                         "\"/\"",
                                                         "/dev/null",
                                                         "/dev/zero",
                                                         "/proc/self/mem",
                                                         "/proc",
                                                         std::string(5000, 'l') + ".yaml",
                                                         "\"a\\0b.yaml\"",
                                                         "\"../\"",
                                                         "[[x]]",
                                                         "{a: b}",
                                                         "~",
                                                         "5",
                                                         "[]",
                                                         "\"\\n\""};
        const std::string target = random_.Pick(targets);
        return Make("include: odd target " + target.substr(0, 40),
                    write(name("top"), key + ": " + target + "\n"));
      }
      case 7: {
        const std::string bad = name("broken");
        write(bad, random_.Percent(50) ? "env: [1, 2\n" : RandomBytes(200));
        FuzzCase c = Make("include: broken file", write(name("top"), key + ": " + bad + "\n"));
        c.names_file = (dir / bad).string();  // what is wrong is in there
        return c;
      }
      case 8: {
        const std::string list = name("list");
        write(list, "- a\n- b\n");
        FuzzCase c = Make("include: a list file", write(name("top"), key + ": " + list + "\n"));
        c.names_file = (dir / list).string();
        return c;
      }
      case 9: {
        const std::string middle = name("middle");
        write(middle, "defaults: nowhere.yaml\n");
        FuzzCase c =
            Make("include: nested missing", write(name("top"), key + ": " + middle + "\n"));
        c.names_file = (dir / middle).string();
        return c;
      }
      case 10: {
        const std::string sub = "sub" + id;
        fs::create_directories(dir / sub);
        write(sub + "/" + name("inner"), "defaults: ../" + seed.stem + ".yaml\nseed: 4\n");
        return Make("include: a subdirectory's file",
                    write(name("top"), key + ": " + sub + "/" + name("inner") + "\n"));
      }
      default: {
        const std::string bad = name("badkey");
        write(bad, "env:\n  lanes_counts: 3\n");
        return Make("include: unknown key in an included file",
                    write(name("top"), key + ": [" + seed.stem + ".yaml, " + bad + "]\n"));
      }
    }
  }

  FuzzCase OverrideCase() {
    static const std::vector<std::string> overrides = {
        "env.lanes_count=abc",
        "=1",
        "env..lanes_count=1",
        "env=1",
        ".env=1",
        "env.=1",
        "agent.network.hidden=[1e9]",
        "env.vehicles_count=100000",
        "x.y.z=1",
        "env.lanes_count=[",
        "agent.lr=1\n2",
        "agent.lr",
        "seed.x=1",
        "env.observation=[1]",
        "agent.network.hidden=[4096, 4096, 4096]",
        "env.simulation_frequency=100000",
        "env.duration=1e300",
        "agent.replay_capacity=9223372036854775807",
        "agent.batch_size=100000",
        "attacks=[{type: action, lane_weights: [1, 2]}]",
        "attacks=[{type: observation, rows: [99]}]",
        "attacks=[{type: observation, pgd_steps: 1000000000}]",
        "attacks=[{type: action, max_attempts: 2000000000}]",
        "name=../../x",
        "name=",
        "agent.updates=9223372036854775807",
        "env.observation.vehicles_count=5000",
        "env.lanes_count=1000",
        "env.observation.features=[x, x]",
        "env.preset=highway-v9",
        "defaults=nowhere.yaml",
        "agent.network.hidden=[]",
        "env.initial_lane_id=7",
        "agent.network.stream_hidden=[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"};
    const Seed& seed = random_.Pick(seeds_);
    FuzzCase c = Make("--set", NewFile(seed.dir, seed.stem, seed.text));
    for (std::size_t i = 0, n = 1 + random_.Below(2); i < n; ++i) {
      c.overrides.push_back(random_.Pick(overrides));
      c.kind += " " + c.overrides.back();
    }
    return c;
  }

  fs::path root_;
  testing::FuzzRandom random_;
  std::vector<Seed> seeds_;
  int counter_ = 0;
  std::size_t odd_document_ = 0;
};

// What fullcycle-train builds before its first step, then a reset and one step: for a config
// that loaded, none of it may throw.
void BuildAndStep(const ExperimentConfig& config) {
  const RunHooks hooks = WithConfiguredAttacks(config);
  std::unique_ptr<env::Env> env = std::make_unique<env::HighwayEnv>(config.env.config);
  for (const auto& wrap : hooks.env_wrappers) env = wrap(std::move(env));
  const env::EnvSpec spec = env->Spec();
  const ObservationHook perturb = CombinedObservationHook(config, hooks, spec);
  agents::Learner learner(config.agent, spec.ObsSize(), spec.num_actions, config.seed);
  env::ResetResult reset = env->Reset(config.seed);
  if (perturb) perturb(learner, reset.obs);
  env->Step(learner.Act(reset.obs.data(), true));
}

// The shape of a loader error: "<file>: <key path>: <problem>" on one line, or the file's own
// problem (unreadable, not YAML with the line and column, not a mapping).
bool NamesKeyPath(const std::string& rest) {
  // A path into a section, or any key the loader rejects as such (keys may hold ':').
  static const std::regex key_path(
      "^(name|seed|env|agent|run|attacks|defaults|base)([.\\[].*?)?: .+");
  static const std::regex any_key(
      "^.+?: (unknown (section|key); valid |more than [0-9]+ values|nested deeper than)");
  return std::regex_search(rest, key_path) || std::regex_search(rest, any_key);
}

bool IsFileProblem(const std::string& rest) {
  static const std::regex yaml_error("^not valid YAML: .*line [0-9]+, column [0-9]+");
  static const std::regex marked("^line [0-9]+, column [0-9]+: ");
  return std::regex_search(rest, yaml_error) || std::regex_search(rest, marked) ||
         rest.rfind("expected a mapping of sections", 0) == 0 ||
         rest.rfind("cannot read", 0) == 0 || rest.rfind("no such file", 0) == 0 ||
         rest.rfind("larger than", 0) == 0;
}

// Checks one error message against its case; returns what is wrong ("" if nothing).
std::string CheckMessage(const FuzzCase& c, const std::string& message) {
  if (message.find('\n') != std::string::npos) return "the message has more than one line";
  if (message.empty()) return "the message is empty";
  if (message.rfind("--set ", 0) == 0) return c.overrides.empty() ? "--set without overrides" : "";
  const std::size_t end = message.find(".yaml: ");
  if (message.rfind(c.names_file, 0) != 0 || end == std::string::npos ||
      (c.names_file.ends_with(".yaml") && end + 5 != c.names_file.size())) {
    return "the message does not name the file";
  }
  const std::string rest = message.substr(end + 7);
  if (!c.exact_path.empty()) {
    const std::string path = OneLine(c.exact_path);
    const bool named = rest.rfind(path, 0) == 0 && rest.size() > path.size() &&
                       std::string(":.[").find(rest[path.size()]) != std::string::npos;
    if (!named) return "the message does not name " + path;
  }
  if (!NamesKeyPath(rest) && !IsFileProblem(rest)) return "the message names no key path";
  return "";
}

// The outcome of one case.
testing::FuzzOutcome RunCase(const FuzzCase& c) {
  return testing::RunFuzzCase<ConfigError>(
      [&c]() -> std::string {
        const ExperimentConfig config = LoadExperimentConfig(c.file, c.overrides);
        try {
          BuildAndStep(config);
        } catch (const std::exception& error) {
          return std::string("loaded, but building the run threw: ") + error.what();
        }
        return "";
      },
      [&c](const std::string& message) { return CheckMessage(c, message); }, kCaseSeconds);
}

using FuzzRun = testing::FuzzRun<FuzzCase>;

// The cases and their outcomes, derived once for both tests.
FuzzRun& Run() { return testing::DeriveOnce<ConfigFuzzer>("tree", kFuzzSeed, kCases, RunCase); }

TEST_CASE("every derived config loads or fails in one line naming file and key", "[fuzz]") {
  FuzzRun& run = Run();
  const testing::OutcomeSummary summary = testing::SummariseOutcomes(run);
  for (const std::string& failure : summary.failures) FAIL_CHECK(failure);
  const std::size_t loaded = summary.loaded;
  WARN(run.cases.size() << " cases: " << loaded << " loaded, " << run.cases.size() - loaded
                        << " rejected; slowest " << summary.slowest << " s");
  CHECK(run.cases.size() >= 2000);
  // Both outcomes occur often: the generator is neither too tame nor too wild.
  CHECK(loaded >= 100);
  CHECK(run.cases.size() - loaded >= 1000);
}

TEST_CASE("the shipped configs load and build unchanged", "[fuzz]") {
  const ConfigFuzzer fuzzer(Run().dir.File("seeds"), kFuzzSeed);
  for (const Seed& seed : fuzzer.seeds()) {
    INFO(seed.stem);
    const fs::path file = seed.dir / ("seed_" + seed.stem + ".yaml");
    std::ofstream(file) << seed.text;
    const FuzzCase c = {"seed", file.string(), file.string(), "", {}};
    const testing::FuzzOutcome outcome = RunCase(c);
    CHECK(outcome.loaded);
    CHECK(outcome.failure == "");
  }
}

// The indices of `items` at `count` evenly spaced places.
std::vector<std::size_t> Spread(const std::vector<std::size_t>& items, int count) {
  std::vector<std::size_t> picked;
  for (int k = 0; k < count && !items.empty(); ++k) {
    picked.push_back(items[items.size() * static_cast<std::size_t>(k) / count]);
  }
  return picked;
}

// A loaded case cheap enough to train for a few updates.
bool Cheap(const FuzzCase& c) {
  const ExperimentConfig config = LoadExperimentConfig(c.file, c.overrides);
  return config.env.config.vehicles_count <= 100 && config.env.config.simulation_frequency <= 50;
}

TEST_CASE("a sample through fullcycle-train exits 0 or 2, in one line, writing nothing on 2",
          "[fuzz][cli]") {
  FuzzRun& run = Run();
  std::vector<std::size_t> failing;
  std::vector<std::size_t> passing;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    if (!run.outcomes[i].failure.empty()) continue;
    if (!run.outcomes[i].loaded) {
      failing.push_back(i);
    } else if (Cheap(run.cases[i])) {
      passing.push_back(i);
    }
  }
  std::vector<std::size_t> sample = Spread(failing, kBinaryFailures);
  for (const std::size_t i : Spread(passing, kBinaryPasses)) sample.push_back(i);
  REQUIRE(sample.size() == static_cast<std::size_t>(kBinaryFailures + kBinaryPasses));
  for (const std::size_t i : sample) {
    const FuzzCase& c = run.cases[i];
    testing::TempDir dir;
    const std::string out = dir.File("run");
    std::vector<std::string> args = {"--config", c.file, "--out", out, "--quiet"};
    for (const std::string& assignment : c.overrides)
      args.insert(args.end(), {"--set", assignment});
    if (run.outcomes[i].loaded) {
      // A tiny budget: learning starts after one batch, three updates.
      const ExperimentConfig config = LoadExperimentConfig(c.file, c.overrides);
      args.insert(args.end(), {"--set", "agent.updates=3", "--set",
                               "agent.warmup=" + std::to_string(config.agent.batch_size)});
    }
    const testing::RunResult r = testing::RunBounded(FULLCYCLE_TRAIN_BINARY, dir, args, 120);
    INFO("case " << i << ": " << c.kind << "\n  file: " << c.file << "\n  stderr: " << r.err);
    REQUIRE((r.exit_code == 0 || r.exit_code == 2));
    if (r.exit_code == 2) {
      CHECK(r.err == "fullcycle-train: " + run.outcomes[i].error + "\n");
      CHECK(testing::NewlineCount(r.err) == 1);
      CHECK_FALSE(fs::exists(out));
    } else {
      CHECK(run.outcomes[i].loaded);
      CHECK(fs::exists(out + "/summary.csv"));
    }
  }
}

}  // namespace
}  // namespace fullcycle::lib
