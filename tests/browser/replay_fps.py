"""Frames per second of a replay page in headless Chromium, measured in
the page: it plays FRAMES frames, one tick each, as fast as the browser
paints, rendering the heat map(s), the UAVs and the timeline every frame.

    python3 tests/browser/replay_fps.py CHROMIUM o/replay.html [FRAMES]
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402


def main(chromium, page, frames=300):
    url = "file://" + os.path.abspath(page) + "#tick=0"
    steps = [
        {"viewport": [1280, 900]},
        {"goto": url},
        {"wait": "window.replay !== undefined", "timeout_ms": 60000},
        {"eval": "window.replay.bench(%d)" % frames, "name": "bench"},
    ]
    out = cdp.run(chromium, steps)
    if out["failed"] or out["errors"]:
        print(json.dumps(out))
        return 1
    b = out["values"]["bench"]
    print("%d frames in %.0f ms: %.1f frames/s (%.1f ms of drawing a frame)" % (b["frames"], b["ms"], b["fps"], b["render_ms"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], *(int(a) for a in sys.argv[3:4])))
