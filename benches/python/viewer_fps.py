"""How fast the viewer draws a long team run and a swarm (a benchmark, not a test: `make bench` runs it).

Three agents wander for 10,000 time units in the paper's room, and 2,000 robots run the paper's task for 300
time units in a 1024 x 1024 building (`paper_room_1024`); each exported page is opened in Debian's headless
chromium and draws 240 frames (the swarm 60) at 1x, 10x and 100x, each frame rasterized before the next. 60
frames a second needs 16.6 ms a frame.

    .venv/bin/python benches/python/viewer_fps.py [--agents 2000] [--steps 300]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import cleansweep
from cleansweep.viewer import export_html


def frame_times(browser, page_file: Path, frames: int) -> tuple[float, list[tuple[int, float]]]:
    """Seconds to open the page, and the ms per frame at 1x, 10x and 100x."""
    page = browser.new_page(viewport={"width": 1100, "height": 820})
    t0 = time.perf_counter()
    page.goto(page_file.as_uri())
    page.wait_for_function("document.body.dataset.ready === '1' || document.body.dataset.error", timeout=300_000)
    opened = time.perf_counter() - t0
    out = []
    for speed in (1, 10, 100):
        page.evaluate(f"viewer.speed = {speed}; viewer.setTime(0)")
        out.append((speed, page.evaluate(f"viewer.benchmark({frames})")))
    page.close()
    return opened, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=2000, help="the swarm's robots (default 2000)")
    ap.add_argument("--steps", type=int, default=300, help="the swarm's time units (default 300)")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    with tempfile.TemporaryDirectory() as tmp:
        long_dir, swarm_dir = Path(tmp) / "long", Path(tmp) / "swarm"
        r = cleansweep.run(seed=2, agents=3, behavior="random_wander", max_steps=10_000)
        r.save(long_dir, figure=False)
        s = cleansweep.run(seed=0, agents=args.agents, world="paper_room_1024", max_steps=args.steps)
        s.save(swarm_dir, figure=False)
        cases = [
            (f"64 x 64 room, 3 agents, {r.summary['steps']:,} time units", export_html(long_dir, Path(tmp) / "long.html"), 240),
            (f"1024 x 1024 building, {args.agents:,} robots, {s.summary['steps']:,} time units", export_html(swarm_dir, Path(tmp) / "swarm.html"), 60),
        ]
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=chromium, args=["--headless", "--no-sandbox", "--disable-gpu"])
            for name, page_file, frames in cases:
                opened, times = frame_times(b, page_file, frames)
                print(f"viewer: {name} (page {page_file.stat().st_size / 1e6:.1f} MB, opened in {opened:.1f} s)")
                for speed, ms in times:
                    print(f"  {speed:>3}x: {ms:6.1f} ms per frame ({'meets' if ms < 16.6 else 'misses'} 60 fps: 16.6 ms)")
            b.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
