#!/usr/bin/env python3
"""Python's torch reads the model.pt that fullcycle-train writes, and acts like the C++ agent.

For each network kind (the MLP of DQN / Double DQN, the dueling network with separate streams
and with a shared trunk, relu and tanh), trains a tiny run and checks:

  1. torch.jit.load and torch.load open model.pt and give the same tensors;
  2. the keys, shapes and dtypes are those of the network that the run's config.yaml describes
     (online.* and target.* as in agents/q_network.h, adam.*, counters.*, integrity.checksum),
     the Adam moments cover every online parameter, and the counters match summary.csv;
  3. a plain torch.nn rebuild of the Q-network takes the online.* tensors with
     load_state_dict(strict=True);
  4. the rebuilt network, acting greedily in Python on the observations fullcycle-sim records,
     drives the same episodes as fullcycle-eval's C++ greedy policy: the same number of steps,
     return, mean speed, reasonable-action rate, crashes and successes, for several seeds;
  5. if fullcycle-eval has a --print-q option (or --print-q-binary names a program with the same
     interface), the Q-values of fixed observations agree with the C++ network's.

Usage: checkpoint_read_test.py BIN_DIR [--print-q-binary PROGRAM] [--keep DIR]
BIN_DIR holds fullcycle-train, fullcycle-sim and fullcycle-eval. Exit code 77 (skipped) when
torch or yaml cannot be imported, 1 on a failed check, 0 when everything passed.

--print-q interface: `PROGRAM --checkpoint MODEL --config CONFIG --print-q OBS_CSV` reads one
observation per row of OBS_CSV (obs_size comma-separated floats, no header) and prints a CSV
with the header q_0,...,q_{n-1},greedy_action and one row per observation: the online
network's Q-values (round-trip decimal) and the action GreedyAction picks.
"""

import argparse
import csv
import io
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import warnings

SKIP = 77
NAME = "checkpoint_read_test"

try:
    import torch
    import yaml
except ImportError as error:  # python3-torch (which brings python3-yaml) is not installed
    print(f"{NAME}: SKIP: {error} (apt-get install python3-torch)")
    sys.exit(SKIP)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SMOKE = os.path.join(ROOT, "configs", "smoke.yaml")
CHECKPOINT_FORMAT_VERSION = 2  # agents/checkpoint.h kCheckpointFormatVersion
ENOUGH_SEEDS = 4  # episodes compared per case
MAX_SEEDS = 10
TIE_MARGIN = 1e-4  # a greedy choice this close to a tie may round the other way in C++

# Every case: configs/smoke.yaml with 10-step episodes (each fullcycle-sim or -eval call costs
# about a second, mostly loading LibTorch), plus these fullcycle-train --set overrides.
COMMON = ["env.duration=10"]
CASES = [
    ("double_dqn_mlp_relu", []),
    ("dqn_mlp_tanh_normal_init",
     ["agent.algorithm=dqn", "agent.network.hidden=[48]", "agent.network.activation=tanh",
      "agent.network.init=normal"]),
    ("dueling_separate_streams", ["agent.algorithm=dueling_dqn"]),
    ("dueling_shared_trunk_tanh",
     ["agent.algorithm=dueling_dqn", "agent.network.dueling_layout=shared_trunk",
      "agent.network.hidden=[32]", "agent.network.stream_hidden=[24,16]",
      "agent.network.activation=tanh"]),
]


class CheckFailed(Exception):
    pass


def check(condition, message):
    if not condition:
        raise CheckFailed(message)


def run(args, **kwargs):
    try:
        result = subprocess.run(args, capture_output=True, text=True, **kwargs)
    except OSError as error:
        raise CheckFailed(f"cannot run {args[0]}: {error}") from error
    if result.returncode != 0:
        raise CheckFailed(f"{' '.join(args)} exited {result.returncode}: {result.stderr.strip()}")
    return result.stdout


# ---- the network, rebuilt in plain torch.nn from config.yaml ----------------------------------

class LinearStack(torch.nn.Module):
    """agents/q_network.h LinearStack: Linear layers named "0", "1", ... with the activation
    between them (and after the last one when activate_last)."""

    def __init__(self, in_features, widths, activation, activate_last):
        super().__init__()
        self.activation = torch.tanh if activation == "tanh" else torch.relu
        self.activate_last = activate_last
        self.count = len(widths)
        for i, width in enumerate(widths):
            self.add_module(str(i), torch.nn.Linear(in_features, width))
            in_features = width

    def forward(self, x):
        for i in range(self.count):
            x = getattr(self, str(i))(x)
            if self.activate_last or i + 1 < self.count:
                x = self.activation(x)
        return x


class MlpQNetwork(torch.nn.Module):
    """obs -> hidden... -> num_actions; parameters q.<i>.weight|bias."""

    def __init__(self, obs_size, num_actions, network):
        super().__init__()
        self.q = LinearStack(obs_size, list(network["hidden"]) + [num_actions],
                             network["activation"], activate_last=False)

    def forward(self, obs):
        return self.q(obs)


class DuelingQNetwork(torch.nn.Module):
    """Q = V + (A - mean A); separate_streams: V and A each read obs; shared_trunk: a trunk
    (activated after its last layer too) feeds both. Parameters trunk.*, value.*, advantage.*."""

    def __init__(self, obs_size, num_actions, network):
        super().__init__()
        activation = network["activation"]
        stream_in = obs_size
        self.trunk = None
        if network["dueling_layout"] == "shared_trunk":
            self.trunk = LinearStack(obs_size, network["hidden"], activation, activate_last=True)
            stream_in = network["hidden"][-1]
        stream = list(network["stream_hidden"])
        self.value = LinearStack(stream_in, stream + [1], activation, activate_last=False)
        self.advantage = LinearStack(stream_in, stream + [num_actions], activation,
                                     activate_last=False)

    def forward(self, obs):
        features = obs if self.trunk is None else self.trunk(obs)
        value = self.value(features)
        advantage = self.advantage(features)
        return value + (advantage - advantage.mean(dim=1, keepdim=True))


def observation_shape(env):
    observation = env["observation"]
    check(observation["type"] == "Kinematics", f"unexpected observation type {observation}")
    return observation["vehicles_count"], len(observation["features"])


def build_network(config, num_actions=5):
    rows, features = observation_shape(config["env"])
    agent = config["agent"]
    network_class = DuelingQNetwork if agent["algorithm"] == "dueling_dqn" else MlpQNetwork
    return network_class(rows * features, num_actions, agent["network"])


def first_argmax(values):
    best = 0
    for i in range(1, len(values)):
        if values[i] > values[best]:
            best = i
    return best


# ---- 1-3: the archive --------------------------------------------------------------------------

def load_archive(model_path):
    scripted = torch.jit.load(model_path)
    state = {key: value.detach().clone() for key, value in scripted.state_dict().items()}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "torch.load received a TorchScript archive"
        via_load = torch.load(model_path).state_dict()
    check(sorted(via_load) == sorted(state), "torch.load and torch.jit.load give other keys")
    for key, value in via_load.items():
        check(torch.equal(value, state[key]), f"torch.load and torch.jit.load differ on {key}")
    return state


def check_archive(state, config, summary):
    online = build_network(config)
    expected = {}
    for prefix in ("online", "target"):
        for key, value in online.state_dict().items():
            expected[f"{prefix}.{key}"] = (tuple(value.shape), torch.float32)
    parameters = sum(p.numel() for p in online.parameters())
    expected["adam.exp_avg"] = ((parameters,), torch.float32)
    expected["adam.exp_avg_sq"] = ((parameters,), torch.float32)
    for key in ("counters.updates_done", "counters.env_steps", "counters.format_version",
                "integrity.checksum"):
        expected[key] = ((), torch.int64)
    missing = sorted(set(expected) - set(state))
    extra = sorted(set(state) - set(expected))
    check(not missing and not extra, f"keys differ from the config's network: missing {missing}, "
          f"unexpected {extra}")
    for key, (shape, dtype) in expected.items():
        got = (tuple(state[key].shape), state[key].dtype)
        check(got == (shape, dtype), f"{key}: {got}, expected {(shape, dtype)}")
    for key, value in state.items():
        if value.dtype == torch.float32:
            check(bool(torch.isfinite(value).all()), f"{key} holds a non-finite value")
    check(int(state["counters.format_version"]) == CHECKPOINT_FORMAT_VERSION,
          f"counters.format_version is {int(state['counters.format_version'])}")
    check(int(state["counters.updates_done"]) == config["agent"]["updates"] ==
          int(summary["updates"]), "counters.updates_done, agent.updates and summary.csv differ")
    check(int(state["counters.env_steps"]) == int(summary["env_steps"]),
          "counters.env_steps differs from summary.csv's env_steps")
    check(not torch.equal(state["adam.exp_avg_sq"], torch.zeros(parameters)),
          "Adam's second moments are all zero after training")


def network_from_state(config, state, prefix):
    net = build_network(config)
    weights = {key[len(prefix) + 1:]: value for key, value in state.items()
               if key.startswith(prefix + ".")}
    net.load_state_dict(weights, strict=True)  # raises on any missing or unexpected key
    net.eval()
    return net


# ---- 4: closed-loop greedy episodes, Python's policy on the C++ simulator ----------------------

def sim_records(bin_dir, config_path, seed, actions, work):
    out = os.path.join(work, f"sim-{seed}.jsonl")
    run([os.path.join(bin_dir, "fullcycle-sim"), "--config", config_path, "--seed", str(seed),
         "--actions", ",".join(map(str, actions)), "--out", out])
    with open(out) as f:
        records = [json.loads(line) for line in f]
    return [r for r in records if r["type"] in ("reset", "step")]


def python_greedy_episode(net, bin_dir, config_path, seed, steps, work):
    """Steps the simulator with Python's greedy actions. Each fullcycle-sim call replays the
    actions chosen so far and repeats the last one after them; every record up to the first
    step whose action Python would not have chosen is on Python's own trajectory."""
    chosen = []      # Python's greedy actions
    margins = []     # Q gap between the best and second-best action, per step
    observations = []
    while True:
        filler = chosen[-1] if chosen else 1
        # More actions than the episode can take: the unused ones only draw a warning.
        actions = chosen + [filler] * (2 * steps - len(chosen))
        records = sim_records(bin_dir, config_path, seed, actions, work)
        k = len(chosen)
        while True:
            record = records[k]  # the state before action k
            check(record["type"] == ("reset" if k == 0 else "step"), "unexpected record order")
            if k > 0 and (record["terminated"] or record["truncated"]):
                return chosen, margins, observations, records[:k + 1]
            obs = torch.tensor(record["obs"], dtype=torch.float32).reshape(1, -1)
            with torch.no_grad():
                q = net(obs)[0].tolist()
            action = first_argmax(q)
            ordered = sorted(q, reverse=True)
            margins.append(ordered[0] - ordered[1])
            observations.append(obs[0].tolist())
            chosen.append(action)
            if k + 1 >= len(records) or records[k + 1]["action"] != action:
                break  # the run went on with another action: replay with the new choice
            k += 1
        check(len(chosen) <= 2 * steps, "the episode did not end within the configured steps")


def episode_metrics(records, lanes_count):
    """The five metrics of one episode as fullcycle-eval computes them (lib/metrics.h)."""
    steps = records[1:]
    reasonable = 0
    target_lane = records[0]["ego"]["target_lane"]
    for step in steps:
        action = step["action"]
        on_road = step["info"]["rewards"]["on_road_reward"] == 1.0
        ok = on_road and not (action == 0 and target_lane == 0) and not (
            action == 2 and target_lane == lanes_count - 1)
        reasonable += 1 if ok else 0
        target_lane = step["ego"]["target_lane"]
    last = steps[-1]
    crashed = bool(last["info"]["crashed"])
    success = bool(last["truncated"]) and not crashed and reasonable == len(steps)
    episode_return = 0.0
    speed_sum = 0.0
    for step in steps:
        episode_return += step["reward"]
        speed_sum += step["info"]["speed"]
    return {
        "alp": float(len(steps)), "asp": speed_sum / len(steps),
        "rr": 100.0 * reasonable / len(steps), "sr": 100.0 if success else 0.0,
        "episodes": 1, "crashes": int(crashed), "successes": int(success),
        "mean_return": episode_return,
    }


def cpp_metrics(bin_dir, model_path, config_path, seed):
    text = run([os.path.join(bin_dir, "fullcycle-eval"), "--checkpoint", model_path,
                "--config", config_path, "--episodes", "1", "--seed", str(seed)])
    row = next(csv.DictReader(io.StringIO(text)))
    return {key: (int(value) if key in ("episodes", "crashes", "successes") else float(value))
            for key, value in row.items() if key != "fse"}


def close(a, b):
    return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)


def check_greedy_episodes(net, bin_dir, model_path, config_path, config, work):
    """Seeds 0, 1, ... until ENOUGH_SEEDS episodes free of near-ties agree with fullcycle-eval
    and Python chose at least two different actions in them (MAX_SEEDS at most)."""
    steps = int(round(config["env"]["duration"] * config["env"]["policy_frequency"]))
    lanes_count = config["env"]["lanes_count"]
    compared = 0
    actions_seen = set()
    observations = []
    for seed in range(MAX_SEEDS):
        if compared >= ENOUGH_SEEDS and len(actions_seen) >= 2:
            break
        chosen, margins, seen, records = python_greedy_episode(net, bin_dir, config_path, seed,
                                                               steps, work)
        observations += seen
        if min(margins) < TIE_MARGIN:
            print(f"  seed {seed}: a greedy choice within {min(margins):.2g} of a tie, not compared")
            continue
        python = episode_metrics(records, lanes_count)
        cpp = cpp_metrics(bin_dir, model_path, config_path, seed)
        for key, value in python.items():
            check(close(value, cpp[key]), f"seed {seed}: {key} is {cpp[key]!r} in fullcycle-eval "
                  f"but {value!r} for Python's greedy actions {chosen}")
        compared += 1
        actions_seen.update(chosen)
        print(f"  seed {seed}: {len(chosen)} steps, return {python['mean_return']:.6f}, "
              f"actions {''.join(map(str, chosen))}: same as fullcycle-eval")
    check(compared >= ENOUGH_SEEDS,
          f"only {compared} of {MAX_SEEDS} seeds were free of near-ties")
    check(len(actions_seen) >= 2, f"in {compared} episodes the policy chose only actions "
          f"{sorted(actions_seen)}: too little to tell networks apart")
    return observations


# ---- 5: Q-values of fixed observations, when a C++ program prints them -------------------------

def print_q_program(bin_dir, override):
    if override:
        return override
    eval_binary = os.path.join(bin_dir, "fullcycle-eval")
    help_text = subprocess.run([eval_binary, "--help"], capture_output=True, text=True).stdout
    return eval_binary if "--print-q" in help_text else None


def check_q_values(program, net, model_path, config_path, observations, work):
    rng = random.Random(7)
    size = len(observations[0])
    fixed = observations[::3] + [[rng.uniform(-1.0, 1.0) for _ in range(size)] for _ in range(20)]
    obs_path = os.path.join(work, "observations.csv")
    with open(obs_path, "w") as f:
        for row in fixed:
            f.write(",".join(repr(float(torch.tensor(v, dtype=torch.float32))) for v in row) + "\n")
    with open(obs_path) as f:
        fixed_tensor = torch.tensor([[float(v) for v in line.split(",")] for line in f],
                                    dtype=torch.float32)
    text = run([program, "--checkpoint", model_path, "--config", config_path,
                "--print-q", obs_path])
    rows = list(csv.reader(io.StringIO(text)))
    check(rows and "greedy_action" in rows[0], f"{program} printed no greedy_action column")
    n = rows[0].index("greedy_action")
    check(rows[0] == [f"q_{i}" for i in range(n)] + ["greedy_action"], f"header {rows[0]}")
    cpp_q = torch.tensor([[float(v) for v in row[:n]] for row in rows[1:]], dtype=torch.float64)
    cpp_greedy = [int(row[n]) for row in rows[1:]]
    check(cpp_q.shape == (len(fixed), n), f"{program} printed {tuple(cpp_q.shape)} Q-values")
    with torch.no_grad():
        py_q = net(fixed_tensor).double()
    error = (py_q - cpp_q).abs().max().item()
    scale = max(1.0, cpp_q.abs().max().item())
    check(error <= 1e-5 * scale, f"Q-values differ by up to {error:.3g} (scale {scale:.3g})")
    for i, row in enumerate(py_q.tolist()):
        ordered = sorted(row, reverse=True)
        if ordered[0] - ordered[1] >= TIE_MARGIN:
            check(first_argmax(row) == cpp_greedy[i], f"observation {i}: greedy action differs")
    print(f"  Q-values of {len(fixed)} fixed observations: max difference {error:.3g}")


# ---- main --------------------------------------------------------------------------------------

def run_case(name, overrides, bin_dir, print_q, work):
    print(f"{NAME}: {name}")
    run_dir = os.path.join(work, name)
    args = [os.path.join(bin_dir, "fullcycle-train"), "--config", SMOKE, "--out", run_dir,
            "--quiet"]
    for override in COMMON + overrides:
        args += ["--set", override]
    run(args, env=dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1"))
    model_path = os.path.join(run_dir, "model.pt")
    config_path = os.path.join(run_dir, "config.yaml")
    with open(config_path) as f:
        config = yaml.safe_load(f)
    with open(os.path.join(run_dir, "summary.csv")) as f:
        summary = next(csv.DictReader(f))

    state = load_archive(model_path)
    check_archive(state, config, summary)
    online = network_from_state(config, state, "online")
    network_from_state(config, state, "target")
    print(f"  model.pt: {len(state)} tensors, layout of {type(online).__name__} "
          f"{[k for k in online.state_dict()]}")
    observations = check_greedy_episodes(online, bin_dir, model_path, config_path, config,
                                         run_dir)
    if print_q:
        check_q_values(print_q, online, model_path, config_path, observations, run_dir)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bin_dir", help="directory of fullcycle-train, -sim and -eval")
    parser.add_argument("--print-q-binary", help="program with the --print-q interface")
    parser.add_argument("--keep", help="work in this directory and keep it")
    args = parser.parse_args()
    torch.set_num_threads(1)
    for tool in ("fullcycle-train", "fullcycle-sim", "fullcycle-eval"):
        if not os.access(os.path.join(args.bin_dir, tool), os.X_OK):
            print(f"{NAME}: FAIL: no {tool} in {args.bin_dir}", file=sys.stderr)
            return 1
    print_q = print_q_program(args.bin_dir, args.print_q_binary)
    if not print_q:
        print(f"{NAME}: fullcycle-eval has no --print-q: Q-values are compared through the "
              "greedy episodes only")
    work = args.keep or tempfile.mkdtemp(prefix=NAME + ".")
    os.makedirs(work, exist_ok=True)
    failed = 0
    try:
        for name, overrides in CASES:
            try:
                run_case(name, overrides, args.bin_dir, print_q, work)
            except CheckFailed as error:
                failed += 1
                print(f"{NAME}: FAIL: {name}: {error}", file=sys.stderr)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(f"{len(CASES) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
