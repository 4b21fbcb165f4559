"""How fast the viewer draws a long team run (a benchmark, not a test: `make bench` runs it).

Three agents wander for 10,000 time units in the paper's room; the exported page is opened in Debian's
headless chromium and draws 240 frames at 1x, 10x and 100x. 60 frames a second needs 16.6 ms a frame.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

import cleansweep
from cleansweep.viewer import export_html


def main() -> int:
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp) / "long"
        r = cleansweep.run(seed=2, agents=3, behavior="random_wander", max_steps=10_000)
        r.save(d, figure=False)
        page_file = export_html(d, Path(tmp) / "long.html")
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=chromium, args=["--headless", "--no-sandbox", "--disable-gpu"])
            page = b.new_page(viewport={"width": 1100, "height": 820})
            page.goto(page_file.as_uri())
            page.wait_for_function("document.body.dataset.ready === '1' || document.body.dataset.error", timeout=60_000)
            print(f"viewer: 64 x 64 room, 3 agents, {r.summary['steps']:,} time units")
            for speed in (1, 10, 100):
                page.evaluate(f"viewer.speed = {speed}")
                ms = page.evaluate("viewer.benchmark(240)")
                print(f"  {speed:>3}x: {ms:5.1f} ms per frame ({'meets' if ms < 16.6 else 'misses'} 60 fps: 16.6 ms)")
            b.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
