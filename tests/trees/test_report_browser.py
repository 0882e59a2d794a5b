"""The batch report as a browser shows it: Debian's headless Chromium opens the page, offline, and
is asked over the DevTools protocol what it displays: the tree's SVG with a box per node, every
figure decoded, no request that is not the page itself or its embedded data, no console error,
and a failure's link landing on its node. Skipped where Chromium is not installed (`make test`
installs it where it can: apt-get, as root)."""

from __future__ import annotations

import itertools
import json
import shutil
import subprocess
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from pegbt.trees.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
GIVE_UP = Path(__file__).parent / "reports" / "give_up.yaml"
GIVE_UP_PATH = "/give_up_demo/wait_or_give_up/give_up"
CHROMIUM = next(filter(None, map(shutil.which, ("chromium", "chromium-browser", "google-chrome"))), None)
# no network, no first-run work, no GPU: a browser that only renders the page it is given
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--remote-debugging-port=0",  # the port Chromium picks is written to DevToolsActivePort
)
STARTUP_S = 30.0
EVENT_S = 30.0

pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed: `apt-get install -y chromium` (make test does, as root)"
)


class DevTools:
    """One page's DevTools connection: commands answered in order, the events kept as they come."""

    def __init__(self, socket: Any) -> None:
        self._socket = socket
        self._ids = itertools.count(1)
        self.events: list[dict[str, Any]] = []

    def send(self, method: str, **params: Any) -> dict[str, Any]:
        number = next(self._ids)
        self._socket.send(json.dumps({"id": number, "method": method, "params": params}))
        while True:
            message = json.loads(self._socket.recv(timeout=EVENT_S))
            if message.get("id") == number:
                assert "error" not in message, message
                return dict(message["result"])
            self.events.append(message)

    def wait_for(self, method: str) -> dict[str, Any]:
        while not any(e.get("method") == method for e in self.events):
            self.events.append(json.loads(self._socket.recv(timeout=EVENT_S)))
        return next(e for e in self.events if e.get("method") == method)

    def evaluate(self, expression: str) -> Any:
        result = self.send("Runtime.evaluate", expression=expression, returnByValue=True)
        assert "exceptionDetails" not in result, result
        return result["result"].get("value")


@contextmanager
def chromium(profile: Path) -> Iterator[DevTools]:
    """Headless Chromium on a blank page and a DevTools connection to that page."""
    assert CHROMIUM is not None
    process = subprocess.Popen(
        [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        port_file = profile / "DevToolsActivePort"
        deadline = time.monotonic() + STARTUP_S
        while not (port_file.exists() and port_file.read_text().count("\n") >= 1):
            assert process.poll() is None, f"chromium exited with {process.returncode}"
            assert time.monotonic() < deadline, "chromium wrote no DevTools port"
            time.sleep(0.1)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=STARTUP_S) as answer:
            page = next(t for t in json.load(answer) if t["type"] == "page")
        from websockets.sync.client import connect

        with connect(page["webSocketDebuggerUrl"], max_size=2**26, open_timeout=STARTUP_S) as socket:
            yield DevTools(socket)
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def _failing_report(tmp_path: Path) -> Path:
    """A clock batch whose episodes all fail at one node: its page has a failure to link."""
    results, page = tmp_path / "r.json", tmp_path / "report.html"
    assert main(["run", str(GIVE_UP), "--episodes", "2", "--json", str(results), "--quiet"]) == 0
    assert main(["report", str(results), "--out", str(page)]) == 0
    return page


def _physics_report(tmp_path: Path) -> Path:
    """A physics batch with a trace: its page has both figures and links to episode plots."""
    results, trace, page = tmp_path / "p.json", tmp_path / "p.jsonl", tmp_path / "physics.html"
    run = ["run", str(ROOT / "trees" / "round_hole_insertion.yaml"), "--episodes", "2", "--quiet"]
    assert main([*run, "--cell-param", "time_limit=2 s", "--json", str(results), "--trace", str(trace)]) == 0
    assert main(["report", str(results), "--out", str(page)]) == 0
    return page


def _open(tools: DevTools, page: Path) -> None:
    for domain in ("Page", "Runtime", "Log", "Network"):
        tools.send(f"{domain}.enable")
    # offline: a page that fetched anything (a CDN's script, a font) would fail to load it
    tools.send("Network.emulateNetworkConditions", offline=True, latency=0, downloadThroughput=-1, uploadThroughput=-1)
    tools.events.clear()
    tools.send("Page.navigate", url=page.as_uri())
    tools.wait_for("Page.loadEventFired")


def _problems(tools: DevTools, page: Path) -> list[str]:
    """Console errors, uncaught exceptions, failed loads and requests beyond the page itself."""
    found = []
    for event in tools.events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params["type"] in ("error", "assert"):
            found.append(f"console.{params['type']}: {params['args']}")
        elif method == "Runtime.exceptionThrown":
            found.append(f"exception: {params['exceptionDetails']}")
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            found.append(f"log: {params['entry']['text']}")
        elif method == "Network.loadingFailed":
            found.append(f"failed to load: {params.get('errorText')}")
        elif method == "Network.requestWillBeSent":
            url = params["request"]["url"]
            if url != page.as_uri() and not url.startswith("data:"):
                found.append(f"request: {url}")
    return found


def test_chromium_shows_the_tree_and_the_figures_offline_with_no_console_error(tmp_path) -> None:
    pytest.importorskip("websockets", reason="the DevTools protocol needs websockets (the dev extra)")
    physics, failing = _physics_report(tmp_path), _failing_report(tmp_path)
    with chromium(tmp_path / "profile") as tools:
        _open(tools, physics)
        assert _problems(tools, physics) == []
        tree = tools.evaluate(
            "(() => { const s = document.querySelector('figure.tree svg.tree'); const r = s.getBoundingClientRect();"
            " return {nodes: s.querySelectorAll('g.node').length, width: r.width, height: r.height,"
            " names: [...s.querySelectorAll('g.node > text')].map(t => t.textContent)}; })()"
        )
        assert tree["nodes"] == 6 and tree["width"] > 300 and tree["height"] > 6 * 20  # drawn, not collapsed
        assert "SpiralSearch" in tree["names"] and "◇ @guard ForceBelow" in tree["names"]
        images = tools.evaluate("[...document.images].map(i => [i.complete, i.naturalWidth, i.src.slice(0, 22)])")
        assert len(images) == 2 and all(done and width > 300 for done, width, _ in images)  # decoded, shown
        assert {src for _, _, src in images} == {"data:image/png;base64,"}
        shot = tools.send("Page.captureScreenshot", format="png")["data"]
        assert len(shot) > 10_000  # a page was painted

        _open(tools, failing)
        assert _problems(tools, failing) == []
        landed = tools.evaluate(
            "document.querySelector('#failures ~ table a[href^=\"#node:\"]').click();"
            " [location.hash, document.querySelector(':target').tagName,"
            " document.querySelector(':target').getBoundingClientRect().top]"
        )
        assert landed[0] == f"#node:{GIVE_UP_PATH}" and landed[1] == "g"  # the failure's link lands on its node
        assert landed[2] < 800  # scrolled to it, in the window
