"""The HTML report of a study, checked as a file and in a real headless browser."""

import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest

from contcore import Settings, Study
from contcore.problem import ProblemBuilder
from contcore.report import write_report


def resonance_problem():
    """``Omega - x^2 = 0`` with a fold at ``Omega = 0`` and the sign of ``x`` as stability."""
    b = ProblemBuilder("toy")
    ix = b.add_unknowns("x", [1.0])
    ip = b.add_unknowns("Omega", [1.0])
    b.add_zero("f", lambda v, d: [v[1] - v[0] ** 2], np.r_[ix, ip], dim=1,
               jac=lambda v, d: np.array([[-2 * v[0], 1.0]]))
    b.add_parameters(["Omega"], ip)
    b.add_test("t", lambda v, d: [v[0]], ix, events=["SN"])
    return b.build()


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """Two runs, the second resumed from a UZ label of the first (one graph edge)."""
    study = Study(tmp_path_factory.mktemp("report") / "toy-study")
    problem = resonance_problem()
    first = study.run("sweep", problem, ["Omega"], bounds={"Omega": (-1, 2)}, uz={"Omega": [0.5]},
                      settings=Settings(h0=0.1, hmax=0.2, directions=(1, -1)))
    for run in ("sweep",):
        b = study.load(run)
        x = np.array([u[0] for u in b.solutions])
        study.add_columns(run, {"amp.x1": np.abs(x), "n_unstable": (x < 0).astype(float)})
    uz = next(p for p in first.special_points if p.kind == "UZ")
    child = study.resume("sweep", uz.label, problem=problem, new_name="from-uz", max_steps=5)
    b = study.load(child.name)
    study.add_columns(child.name, {"amp.x1": np.abs([u[0] for u in b.solutions])})
    return study


class Page(HTMLParser):
    """Ids, links, images and scripts of an HTML page."""

    def __init__(self, text):
        super().__init__()
        self.ids, self.links, self.images, self.scripts, self.graph_links = set(), [], [], 0, []
        self._in_svg = False
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        if tag == "svg":
            self._in_svg = True
        if tag == "a" and "href" in attrs:
            (self.graph_links if self._in_svg else self.links).append(attrs["href"])
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        if tag == "script":
            self.scripts += 1

    def handle_endtag(self, tag):
        if tag == "svg":
            self._in_svg = False


def test_report_is_one_file_with_every_run_figure_and_graph_node(study):
    path = write_report(study)
    page = Page(path.read_text())
    assert path == study.folder / "report.html"
    assert page.scripts == 0 and page.images and all(src.startswith("data:image/png;base64,") for src in page.images)
    assert {"run-sweep", "run-from-uz"} <= page.ids
    assert sorted(page.graph_links) == ["#run-from-uz", "#run-sweep"]
    assert all(link[1:] in page.ids for link in page.links + page.graph_links if link.startswith("#"))


def test_graph_edge_is_labelled_with_the_start_label(study):
    text = write_report(study).read_text()
    uz = next(p for p in study.load("sweep").special_points if p.kind == "UZ")
    assert text.count('class="edge"') == 1 and f">UZ{uz.label}</text>" in text


def test_notebook_displays_are_html_tables(study):
    branch = study.load("sweep")
    assert branch._repr_html_().count("<tr>") == 1 + len(branch.special_points)
    assert "from-uz" in study._repr_html_() and "sweep" in study._repr_html_()
    point = branch.special_points[0]
    assert f"{point.kind} {point.label}" in point._repr_html_()


CHECK = """<script>
window.addEventListener("load", () => {
  const images = [...document.images];
  const links = [...document.querySelectorAll("svg a")].map(a => a.getAttribute("href"));
  const result = {images: images.length, decoded: images.filter(i => i.complete && i.naturalWidth > 0).length,
                  links: links.length, missing: links.filter(h => !document.getElementById(h.slice(1)))};
  document.body.setAttribute("data-check", JSON.stringify(result));
  console.log("contcore-check " + JSON.stringify(result));
});
</script>"""


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
        pytest.fail("CI is set but no chromium is installed: .ci/run installs it from the OS packages")
    pytest.skip("no chromium on PATH (apt-get install chromium); under CI=true this test must run")


def test_report_loads_in_headless_chromium_without_errors(study, tmp_path, record_property):
    browser = _chromium()
    page = tmp_path / "checked.html"
    page.write_text(write_report(study).read_text().replace("</body>", CHECK + "</body>"))
    common = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
              f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run([*common, "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                          "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    found = re.search(r'data-check="([^"]*)"', dom.stdout)
    assert found, "the check script did not run"
    result = json.loads(found.group(1).replace("&quot;", '"'))
    assert result["images"] == len(Page(write_report(study).read_text()).images) > 0
    assert result["decoded"] == result["images"]
    assert result["links"] == 2 and result["missing"] == []
    console = [line for line in dom.stderr.splitlines() if "CONSOLE" in line]
    assert any("contcore-check" in line for line in console), "console messages are not captured"
    assert [line for line in console if "contcore-check" not in line] == []
    shot = tmp_path / "report.png"
    subprocess.run([*common, "--window-size=1200,1600", f"--screenshot={shot}", write_report(study).as_uri()],
                   capture_output=True, timeout=120, check=True)
    assert shot.stat().st_size > 20_000
    record_property("report_screenshot", str(shot))  # kept in the pytest tmp dir (and junit xml)
    print(f"report screenshot: {shot}")
