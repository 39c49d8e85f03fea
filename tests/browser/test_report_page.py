#!/usr/bin/python3
"""Browser test of the report of `silo run` in Debian's headless Chromium (ctest label `browser`).

    test_report_page.py --silo build/bin/silo --work DIR

Runs a small study (two amplitudes, two apertures), loads DIR/.../index.html from file:// and
checks: no console errors and nothing loaded but the file; the embedded viewer reaches
data-silo-viewer="ready" with one set per amplitude and aperture; every figure is an inline SVG
that draws, with its glyph references inside its own SVG; the snapshots are the stored deposits
and their discharged states (removed disks, the blocking arch of a clogged run); colour by the
structure fields; the density overlays are the study's ensemble means (the density CSVs).
A screenshot of the page and of the viewer stay in DIR.
"""
import csv
import json
import math
import os
import shutil
import sys
import unittest

from PIL import Image
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import viewer_browser as vb  # noqa: E402

ARGS = None

SCENE = """\
[container]
width = 8.0
aperture = [2.0, 2.6]

[particles]
count = 90

[deposition]
delta = 0.01

[tapping]
amplitudes = [1.5, 3.0]
mc_sweeps = 5
equilibration_taps = 2
production_taps = 6
save_every = 2

[analysis]
rho = 1.0
dtheta = [15.0]

[run]
seed = 3
threads = 1
name = "browser"

[figures]
enabled = true
"""


class ReportPage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        w = ARGS.work
        os.makedirs(w, exist_ok=True)
        scene = os.path.join(w, "browser.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        cls.out = os.path.join(w, "study")
        shutil.rmtree(cls.out, ignore_errors=True)  # a fresh study, not a resumed one of another build
        vb.run([ARGS.silo, "run", scene, "--out", cls.out, "--quiet"])
        with open(os.path.join(cls.out, "summary.json")) as f:
            cls.summary = json.load(f)
        cls.page = os.path.join(cls.out, "index.html")
        cls.driver, cls.profile = vb.start_browser()
        vb.open_page(cls.driver, cls.page)

    @classmethod
    def tearDownClass(cls):
        vb.stop_browser(cls.driver, cls.profile)

    def js(self, script, *args):
        return self.driver.execute_script("const v = document.querySelector('.silo-viewer').siloViewer;" + script,
                                          *args)

    def select_group(self, k):
        Select(self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer select.sv-group")).select_by_index(k)
        vb.settle(self.driver)
        self.assertEqual(self.js("return v.group"), k)

    def go_to(self, index):
        slider = self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer input.sv-range")
        slider.send_keys(Keys.HOME)
        for _ in range(index):
            slider.send_keys(Keys.RIGHT)
        vb.settle(self.driver)
        self.assertEqual(self.js("return v.index"), index)

    def test_loads_from_file_without_errors_and_is_ready(self):
        self.assertEqual(vb.console_errors(self.driver), [])
        states = [e.get_attribute("data-silo-viewer") for e in vb.viewers(self.driver)]
        self.assertEqual(states, ["ready"])
        urls = self.driver.execute_script("return performance.getEntriesByType('resource').map(e => e.name)")
        self.assertEqual(urls, [])
        self.driver.save_screenshot(os.path.join(ARGS.work, "report_page.png"))
        self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer canvas").screenshot(
            os.path.join(ARGS.work, "report_viewer.png"))
        # The canvas is not blank: every disk of the first deposit is drawn.
        pixels = vb.canvas_pixels(self.driver)
        self.assertGreater(pixels["blue"], 200)
        self.assertEqual(self.js("return v.drawn.disks"), self.js("return v.snap().x.length"))
        self.assertGreater(self.js("return v.drawn.disks"), 50)

    def test_figures_are_inline_svg_that_draw(self):
        figures = self.summary["figures"]
        self.assertGreater(len(figures), 5)
        info = self.driver.execute_script("""
            return [...document.querySelectorAll('figure')].map(f => {
              const s = f.querySelector(':scope > svg'), b = s ? s.getBoundingClientRect() : null;
              const uses = s ? [...s.querySelectorAll('use')] : [];
              return {id: f.id, svg: !!s, w: b ? b.width : 0, h: b ? b.height : 0,
                      shapes: s ? s.querySelectorAll('path, use, rect').length : 0, uses: uses.length,
                      foreign: uses.filter(u => {
                        const ref = (u.getAttribute('xlink:href') || u.getAttribute('href') || '').slice(1);
                        const t = document.getElementById(ref);
                        return !t || t.closest('svg') !== s;
                      }).length};
            });""")
        self.assertEqual([f["id"] for f in info], [f[:-4] for f in figures])
        for f in info:
            self.assertTrue(f["svg"], f)
            self.assertGreater(f["w"], 200, f)
            self.assertGreater(f["h"], 100, f)
            self.assertGreater(f["shapes"], 20, f)
            self.assertGreater(f["uses"], 0, f)  # the text of titles and ticks
            self.assertEqual(f["foreign"], 0, f)  # each glyph from its own figure
        duplicates = self.driver.execute_script("""
            const ids = [...document.querySelectorAll('[id]')].map(e => e.id);
            return ids.filter((id, k) => ids.indexOf(id) !== k).length;""")
        self.assertEqual(duplicates, 0)
        # A figure as drawn on the screen: more than the white background.
        el = self.driver.find_element(By.CSS_SELECTOR, "figure > svg")
        self.driver.execute_script("arguments[0].scrollIntoView()", el)
        path = os.path.join(ARGS.work, "report_figure.png")
        el.screenshot(path)
        img = Image.open(path).convert("L")
        dark = sum(1 for p in img.getdata() if p < 128)
        self.assertGreater(dark, 500)
        self.driver.execute_script("window.scrollTo(0, 0)")

    def test_one_set_per_amplitude_and_aperture(self):
        groups = self.js("return v.data.groups.map(g => g.label)")
        expected = ["A = %g, D = %g: %d deposits" % (r["amplitude"], r["aperture"], r["deposits"])
                    for r in self.summary["results"]]
        self.assertEqual(groups, expected)
        options = [o.text for o in Select(
            self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer select.sv-group")).options]
        self.assertEqual(options, expected)

    def test_snapshots_are_the_deposits_and_their_discharges(self):
        clogged_seen = 0
        for g, res in enumerate(self.summary["results"]):
            self.select_group(g)
            labels = self.js("return v.groupData().snapshots.map(s => s.label)")
            self.assertEqual(len(labels), 2 * res["deposits"])
            clogged = 0
            for k in range(res["deposits"]):
                before, after = labels[2 * k], labels[2 * k + 1]
                self.assertTrue(before.startswith("deposit %d (" % k), before)
                self.assertTrue(after.startswith(before + " after the discharge ("), after)
                removed = int(after.rsplit("(", 1)[1].split(" out")[0].split(", ")[-1])
                self.go_to(2 * k + 1)
                n_before = self.js("return v.groupData().snapshots[v.index - 1].x.length")
                self.assertEqual(self.js("return v.drawn.disks"), n_before - removed)
                self.assertEqual(self.js("return v.drawn.ghosts"), removed)  # matched through removed_ids
                if "(clogged" in after:
                    clogged += 1
                    self.assertEqual(self.js("return v.drawn.blocking"), 1, after)
            self.assertEqual(clogged, res["clogged"])
            clogged_seen += clogged
        self.assertGreater(clogged_seen, 0)
        self.select_group(0)
        self.go_to(0)
        self.assertEqual(vb.console_errors(self.driver), [])

    def test_clicking_a_disk_shows_its_id_supports_and_arch(self):
        self.select_group(0)
        self.go_to(1)  # a discharged state: the blocking arch, if clogged
        s = self.js("const s = v.snap(); return {x: s.x, y: s.y, arches: s.arches, blocking: s.blocking}")
        arch = s["blocking"] if s["blocking"] is not None else 0
        i = s["arches"][arch][0]
        vb.click_at(self.driver, s["x"][i], s["y"][i])
        text = self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer .sv-info").text
        self.assertIn("disk %d" % i, text)
        self.assertIn("(pinned)", text)
        self.assertIn("s1", text)
        self.assertIn("arch %d" % arch, text)
        if s["blocking"] is not None:
            self.assertIn("blocking", text)
        self.assertEqual(vb.viewers(self.driver)[0].get_attribute("data-silo-selected"), str(i))
        self.assertEqual(vb.console_errors(self.driver), [])

    def test_colour_by_structure_fields(self):
        self.select_group(0)
        self.go_to(0)
        menu = Select(self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer select.sv-colour"))
        options = [o.text for o in menu.options]
        self.assertEqual(options, ["plain", "height y", "arch membership", "displacement", "cell_area",
                                   "coordination", "local_phi", "psi6"])
        plain = vb.canvas_pixels(self.driver)["hash"]
        for text in options[4:]:
            menu.select_by_visible_text(text)
            self.assertNotEqual(vb.canvas_pixels(self.driver)["hash"], plain, text)
        # The values are those of the structure analysis: a cell area per disk, tiling the box.
        areas = self.js("return v.snap().fields.cell_area")
        self.assertTrue(all(a is not None and a > 0 for a in areas))
        menu.select_by_visible_text("plain")
        self.assertEqual(vb.canvas_pixels(self.driver)["hash"], plain)

    def test_density_overlays_are_the_study_means(self):
        res = self.summary["results"][0]
        self.select_group(0)
        density = self.js("return v.groupData().density")
        self.assertEqual(len(density), len(res["density_csvs"]))
        menu = Select(self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer select.sv-density"))
        plain = vb.canvas_pixels(self.driver)["hash"]
        for k, (overlay, name) in enumerate(zip(density, res["density_csvs"])):
            # The cells and mean densities of the CSV, before and after (the ensemble means).
            with open(os.path.join(self.out, "density", name)) as f:
                rows = list(csv.DictReader(f))
            before = [float(r["density"]) for r in rows if r["stage"] == "before"]
            after = [float(r["density"]) for r in rows if r["stage"] == "after"]
            self.assertEqual(len(overlay["cells"]), len(before), name)
            for got, want in ((overlay["before"], before), (overlay["after"], after)):
                self.assertEqual(len(got), len(want), name)
                for g, w in zip(got, want):
                    if math.isnan(w):
                        self.assertIsNone(g, name)
                    else:
                        self.assertAlmostEqual(g, w, delta=1e-12 * max(1, abs(w)), msg=name)
            self.assertIn("clogged run", overlay["before_label"])
            menu.select_by_index(k + 1)
            vb.settle(self.driver)
            self.assertGreater(self.js("return v.drawn.cells"), 0, name)
            self.assertNotEqual(vb.canvas_pixels(self.driver)["hash"], plain, name)
            values = [o.text for o in Select(
                self.driver.find_element(By.CSS_SELECTOR, ".silo-viewer select.sv-density-value")).options]
            self.assertEqual(values, [overlay["before_label"], overlay["after_label"], "ratio after / before"])
        menu.select_by_index(0)
        self.assertEqual(vb.canvas_pixels(self.driver)["hash"], plain)
        self.assertEqual(vb.console_errors(self.driver), [])


def main():
    global ARGS
    ARGS, argv = vb.parse_arguments(__doc__)
    unittest.main(argv=argv, verbosity=2)


if __name__ == "__main__":
    main()
