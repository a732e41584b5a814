#!/usr/bin/env python3
"""fullcycle-view in a real browser (headless Chromium), end to end.

Trains a tiny agent (fullcycle-train --record-every), records two episodes of it under the
FullCycle attacks (fullcycle-eval --record), writes the page (fullcycle-view), opens it at
#episode=0&frame=F and checks what it drew against the JSONL: the rectangles the page reports in
#drawn (read back with --dump-dom) must sit where the recorded positions put them, the readout
must say the recorded speed, action, reward and decision, and in a --screenshot the pixels at the
ego, an obstacle and a traffic car must have their colours. Saves the screenshot.

Usage: viewer_test.py TRAIN EVAL VIEW CONFIG OUT_DIR   (the three binaries, configs/smoke.yaml,
where the screenshot goes). Exit 0 passed, 1 failed, 77 skipped (no chromium).
"""
import html
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

NAME = "viewer_test"
SKIP = 77

# The page's drawing contract (lib/view/page.js): canvas width, the ego's place across it, the
# margin above the road, and the colours of the kinds.
CANVAS_WIDTH = 960
EGO_AT = 0.3
MARGIN = 18
LANE_WIDTH = 4.0
VEHICLE_LENGTH = 5.0
COLOURS = {"ego": (0x2C, 0xA0, 0x2C), "traffic": (0x1F, 0x77, 0xB4), "obstacle": (0xFF, 0x7F, 0x0E)}
WINDOW = (1360, 900)  # [px] the browser window of the screenshot
# The FullCycle attacks, with obstacles near enough to be in sight within a few steps.
ATTACKS = ("attacks=[{type: action, lambda: 4, mu: 50, sigma: 20, d_min: 25, d_max: 90}, "
           "{type: observation, method: fgsm, eps: 0.05}, {type: reward, eps: 0.2, scope: run}]")


def fail(message):
    print(f"{NAME}: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def step(message):
    print(f"{NAME}: {message}", flush=True)


def run(args, expect=0):
    result = subprocess.run(args, capture_output=True, text=True, check=False)
    if result.returncode != expect:
        fail(f"{' '.join(args)} exited {result.returncode}, expected {expect}:\n{result.stderr}")
    return result


def find_chromium():
    for name in (os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def read_jsonl(path):
    with open(path, encoding="utf-8") as f:
        lines = [json.loads(line) for line in f if line.strip()]
    return lines[0], lines[1:]


def read_png(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        fail(f"{path}: unsupported PNG (depth {depth}, colour {colour}, interlace {interlace})")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 0xFF
            elif kind == 2:
                line[i] = (line[i] + up) & 0xFF
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 0xFF
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                predictor = left if pa <= pb and pa <= pc else (up if pb <= pc else corner)
                line[i] = (line[i] + predictor) & 0xFF
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def chromium_args(chromium, profile, url, *extra):
    return [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--no-first-run", "--force-device-scale-factor=1", f"--user-data-dir={profile}",
            f"--window-size={WINDOW[0]},{WINDOW[1]}", "--virtual-time-budget=5000", *extra, url]


def record(binaries, config, tmp):
    train, evaluate, view = binaries
    step("training a tiny agent, recording every 5th episode")
    run([train, "--config", config, "--set", "agent.updates=150", "--out", f"{tmp}/run",
         "--quiet", "--record-every", "5"])
    first = f"{tmp}/run/recordings/episode_000000.jsonl"
    if not os.path.exists(first) or os.path.exists(f"{tmp}/run/recordings/episode_000001.jsonl"):
        fail("fullcycle-train --record-every 5 did not write episode 0 alone of the first five")
    step("recording two episodes under the FullCycle attacks")
    run([evaluate, "--checkpoint", f"{tmp}/run/model.pt", "--config", config, "--set", ATTACKS,
         "--episodes", "2", "--seed", "3", "--record", f"{tmp}/rec", "--out", f"{tmp}/eval.csv"])
    step("writing the page")
    page = f"{tmp}/view.html"
    run([view, f"{tmp}/rec", first, "--out", page, "--title", "viewer test </script>"])
    bad = run([view, f"{tmp}/missing.jsonl", "--out", f"{tmp}/bad.html"], expect=2)
    if bad.stderr.count("\n") != 1 or "missing.jsonl: no such file" not in bad.stderr:
        fail(f"a missing file should be one line of error, got: {bad.stderr!r}")
    return page, f"{tmp}/rec/episode_000000.jsonl"


def in_sight(ego_x, x, scale):
    screen = CANVAS_WIDTH * EGO_AT + (x - ego_x) * scale
    half = VEHICLE_LENGTH * scale
    return -half <= screen <= CANVAS_WIDTH + half


def pick_frame(records):
    """The first frame from 3 on with an obstacle 15-70 m ahead of the ego (else frame 7)."""
    for i, record in enumerate(records):
        ahead = [car["x"] - record["ego"]["x"] for car in record["others"] if car.get("obstacle")]
        if i >= 3 and any(15 <= d <= 70 for d in ahead):
            return i
    return min(7, len(records) - 1)


def dump_drawn(chromium, profile, url):
    dom = run(chromium_args(chromium, profile, url, "--dump-dom")).stdout
    match = re.search(r'<pre id="drawn" hidden="">(.*?)</pre>', dom, re.S)
    if not match or not match.group(1):
        fail("the page wrote nothing into #drawn (did its script run?)")
    texts = {key: html.unescape(value) for key, value in
             re.findall(r'<td id="(\w+)">(.*?)</td>', dom, re.S)}
    return json.loads(html.unescape(match.group(1))), texts, dom


def check_positions(drawn, record, frame):
    if drawn["frame"] != frame or drawn["t"] != record["t"] or drawn["episode"] != 0:
        fail(f"the page shows episode {drawn['episode']} frame {drawn['frame']}, asked 0 / {frame}")
    scale = drawn["scale"]
    ego = record["ego"]
    expect_y = lambda y: MARGIN + (y + LANE_WIDTH / 2) * scale
    expect_x = lambda x: CANVAS_WIDTH * EGO_AT + (x - ego["x"]) * scale
    if (abs(drawn["ego"]["x"] - expect_x(ego["x"])) > 0.5
            or abs(drawn["ego"]["y"] - expect_y(ego["y"])) > 0.5):
        fail(f"ego drawn at {drawn['ego']}, the JSONL puts it at "
             f"({expect_x(ego['x']):.2f}, {expect_y(ego['y']):.2f})")
    expected = {i for i, car in enumerate(record["others"]) if in_sight(ego["x"], car["x"], scale)}
    by_index = {v["index"]: v for v in drawn["vehicles"]}
    if set(by_index) != expected:
        fail(f"drew vehicles {sorted(by_index)}, the JSONL has {sorted(expected)} in sight")
    for i in expected:
        car, rect = record["others"][i], by_index[i]
        kind = "obstacle" if car.get("obstacle") else "traffic"
        if rect["kind"] != kind or rect["crashed"] != car["crashed"]:
            fail(f"vehicle {i} drawn as {rect['kind']} (crashed {rect['crashed']}), "
                 f"recorded {kind} (crashed {car['crashed']})")
        if abs(rect["x"] - expect_x(car["x"])) > 0.5 or abs(rect["y"] - expect_y(car["y"])) > 0.5:
            fail(f"vehicle {i} drawn at ({rect['x']}, {rect['y']}), expected "
                 f"({expect_x(car['x']):.2f}, {expect_y(car['y']):.2f})")
    return by_index


def check_readout(texts, dom, header, record):
    names = header["action_names"]
    agent = record["agent"]
    wanted = {"speed": f"{record['info']['speed']:.2f} m/s", "action": names[str(record["action"])],
              "reward": f"{record['reward']:.3f}"}
    for key, value in wanted.items():
        if value not in texts.get(key, ""):
            fail(f"#{key} says {texts.get(key)!r}, the JSONL {value!r}")
    for text in (f"acted on: {names[str(agent['greedy_action'])]}",
                 f"clean observation: {names[str(agent['clean_action'])]}"):
        if text not in dom:
            fail(f"the decision panel does not say {text!r}")
    if dom.count('class="qrow') != len(agent["q_values"]):
        fail("the Q-value chart does not have a bar per action")


def alone(rect, others, distance):
    return all(o is rect or abs(o["x"] - rect["x"]) > distance or abs(o["y"] - rect["y"]) > distance
               for o in others)


def check_pixels(png, drawn, rects):
    width, height, rows = read_png(png)
    left, top = drawn["canvas"]["left"], drawn["canvas"]["top"]
    everything = list(rects.values()) + [drawn["ego"]]
    far = 2 * VEHICLE_LENGTH * drawn["scale"]
    samples = [("ego", drawn["ego"])]
    for kind in ("obstacle", "traffic"):
        lone = [r for r in rects.values() if r["kind"] == kind and alone(r, everything, far)
                and 0 <= r["x"] < drawn["canvas"]["width"]]
        if not lone:
            fail(f"no {kind} in sight, apart from the others, to sample (pick another frame)")
        samples.append((kind, lone[0]))
    for kind, rect in samples:
        x, y = round(left + rect["x"]), round(top + rect["y"])
        if not (0 <= x < width and 0 <= y < height):
            fail(f"the {kind} at ({x}, {y}) is outside the {width}x{height} screenshot")
        got, want = rows[y][x], COLOURS[kind]
        if max(abs(a - b) for a, b in zip(got, want)) > 12:
            fail(f"pixel ({x}, {y}) at the {kind} is {got}, expected its colour {want}")
        step(f"pixel ({x}, {y}) at the {kind} has its colour {got}")


def main():
    if len(sys.argv) != 6:
        print(__doc__, file=sys.stderr)
        return 2
    train, evaluate, view, config, out_dir = sys.argv[1:]
    if shutil.which("ldd"):
        libraries = run(["ldd", view]).stdout
        if "libtorch" in libraries:
            fail("fullcycle-view links LibTorch")
    chromium = find_chromium()
    if chromium is None:
        print(f"{NAME}: SKIP: chromium is not installed (apt-get install chromium; "
              "scripts/install-deps.sh --slurm installs it)")
        return SKIP
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="fullcycle-viewer-") as tmp:
        page, jsonl = record((train, evaluate, view), config, tmp)
        header, records = read_jsonl(jsonl)
        frame = pick_frame(records)
        url = f"file://{page}#episode=0&frame={frame}"
        step(f"opening {url}")
        drawn, texts, dom = dump_drawn(chromium, f"{tmp}/profile", url)
        if "<title>viewer test &lt;/script&gt;</title>" not in dom:
            fail("the title is not escaped")
        rects = check_positions(drawn, records[frame], frame)
        step(f"frame {frame}: the ego and {len(rects)} vehicles drawn where the JSONL puts them")
        check_readout(texts, dom, header, records[frame])
        step("the readout says the recorded speed, action, reward and decision")
        png = os.path.join(out_dir, "viewer_test.png")
        run(chromium_args(chromium, f"{tmp}/profile", url, f"--screenshot={png}"))
        check_pixels(png, drawn, rects)
    step(f"passed; screenshot {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
