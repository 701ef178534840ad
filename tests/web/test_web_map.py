#!/usr/bin/env python3
"""test_web_map.py — the live map of `shoal monitor --web` in a real browser (Debian's Chromium,
headless, driven over its DevTools protocol by tests/web/cdp.py).

   shoal run SURVEY --dds D --rate 50     (the default survey, 50x)
   shoal monitor --domain D --web 127.0.0.1:0 --scenario SURVEY
   chromium --headless http://127.0.0.1:PORT/
SURVEY is scenarios/starfish_survey.yaml with its survey group navigating by dead reckoning.

1. Within 5 s of the page loading it shows all five vehicles by name (survey.0, survey.1, lead,
   port, starboard), and the canvas has a vehicle's colour at each one's map position.
2. The event log shows the survey's waypoint events (WAYPOINT_REACHED from the fleet).
3. Steering: a click on `lead` selects it; route mode and two clicks on the map, 40 m and 80 m
   ahead of it, then "Send route": the page shows the fleet's answer (applied), and at the end
   events.csv has the lead's two `waypoint_reached` events of the commanded route, at the clicked
   points (within the guidance's acceptance radius).
4. A depth of 5000 m is refused before it is sent, and the page shows why (outside [0, 1000] m).
5. After the run, every parked vehicle's map position is its last state.csv position to within
   one pixel at the test's zoom, and the status bar says the fleet stopped publishing (STALE).
   The parked survey vehicles' navigation error and sigma on the page are hypot(est_x_m - x_m,
   est_y_m - y_m) and nav_sigma_m of state.csv's row at the page's snapshot time (SURVEY logs at
   10 Hz, the DDS rate, so every published time has a row), within what state.csv's rounding
   allows: it writes x, y, est_x, est_y and sigma to 1 mm (%.3f), so each difference est - x is
   off by at most 1 mm and their hypot by at most sqrt(2) mm (tolerance 1.5e-3 m), sigma by at
   most 0.5 mm (6e-4 m); float32 on the wire adds < 1e-6 m below 10 m. The table shows them as
   "E ± S", and the vehicles on the truth have none.
6. A screenshot is saved (build dir, web_map.png).

Network: as root (CI) the whole test re-runs itself in a network namespace of its own
(`unshare -n`, loopback up), where nothing can leave the machine; otherwise everything binds or
talks to 127.0.0.1 only (shoal's DDS default is loopback-only). Bounded: 120 s at most.
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cdp  # noqa: E402

DOMAIN = 213
NAMES = ["survey.0", "survey.1", "lead", "port", "starboard"]
checks = failures = 0


def check(ok, what):
    global checks, failures
    checks += 1
    if not ok:
        failures += 1
    print(f"  {'ok' if ok else 'FAIL'}: {what}", flush=True)
    return ok


def finish():
    print(f"web map: {checks - failures} passed, {failures} failed")
    print(f"{checks - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


def in_netns():
    """As root, re-run inside a fresh network namespace with loopback up (nothing leaves)."""
    if os.geteuid() != 0 or os.environ.get("SHOAL_TEST_NETNS") or not shutil.which("unshare"):
        return
    env = dict(os.environ, SHOAL_TEST_NETNS="1")
    cmd = "ip link set lo up && exec \"$0\" \"$@\""
    r = subprocess.run(["unshare", "-n", "sh", "-c", cmd, sys.executable, *sys.argv], env=env)
    sys.exit(r.returncode)


def dead_reckoning_survey(tmp):
    """scenarios/starfish_survey.yaml with `navigation: dead_reckoning` on its survey group (the
    line after "  - name: survey") and a state log at 10 Hz, written into tmp with its ../ paths
    made absolute."""
    root = os.path.abspath(".")
    text = open("scenarios/starfish_survey.yaml").read()
    anchor = "  - name: survey\n"
    if anchor not in text:
        raise SystemExit("scenarios/starfish_survey.yaml has no '  - name: survey' line")
    text = text.replace(anchor, anchor + "    navigation: dead_reckoning\n", 1)
    if "  log_rate_hz: 1\n" not in text:
        raise SystemExit("scenarios/starfish_survey.yaml has no '  log_rate_hz: 1' line")
    text = text.replace("  log_rate_hz: 1\n", "  log_rate_hz: 10\n", 1)
    text = text.replace("../", root + "/")
    path = os.path.join(tmp, "starfish_survey.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def main():
    in_netns()
    cli = os.environ.get("SHOAL_CLI")
    out_png = sys.argv[1] if len(sys.argv) > 1 else "web_map.png"
    if not cli:
        print("SHOAL_CLI is not set (run through ctest)")
        sys.exit(1)
    if not check(os.path.exists("/usr/bin/chromium"), "Debian's chromium is installed (scripts/deps.sh --test)"):
        finish()
    tmp = tempfile.mkdtemp(prefix="shoal-web-")
    env = dict(os.environ)
    env.pop("CYCLONEDDS_URI", None)
    procs = []
    browser = None
    try:
        scenario = dead_reckoning_survey(tmp)
        run = subprocess.Popen([cli, "run", scenario, "--dds", str(DOMAIN),
                                "--rate", "50", "-o", f"{tmp}/out", "--no-plots"],
                               stdout=open(f"{tmp}/run.out", "w"), stderr=subprocess.STDOUT, env=env)
        procs.append(run)
        mon = subprocess.Popen([cli, "monitor", "--domain", str(DOMAIN), "--web", "127.0.0.1:0",
                                "--scenario", scenario, "--timeout", "90"],
                               stdout=subprocess.PIPE, stderr=open(f"{tmp}/mon.err", "w"), env=env,
                               text=True)
        procs.append(mon)
        line = mon.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not check(m is not None, f"the monitor prints its loopback address ({line.strip()})"):
            finish()
        url = f"http://127.0.0.1:{m.group(1)}/"
        t_load = time.time()
        browser = cdp.Browser(url, f"{tmp}/chromium")
        browser.call("Page.enable")
        browser.call("Runtime.enable")

        # 1. Five vehicles by name within 5 s.
        got = browser.wait_for(
            "window.shoalMon && shoalMon.keys().length >= 5 && "
            "JSON.stringify(shoalMon.keys().map(k => shoalMon.nameOf(k)).sort())", 10.0)
        dt = time.time() - t_load
        names = json.loads(got) if got else []
        check(sorted(NAMES) == names and dt <= 5.0,
              f"all five vehicles by name within 5 s of loading ({dt:.1f} s: {names})")
        # The canvas shows a vehicle's colour at each one's position (not the sea's). The page is
        # redrawn in the same evaluation as the pixels are read: between a snapshot's arrival and
        # the next animation frame (late in a loaded headless Chromium) the canvas still shows the
        # previous one, and the positions would not be the drawn ones.
        px = browser.js("""(() => { shoalMon.redraw(); const c = document.getElementById('map'), g = c.getContext('2d');
            return shoalMon.keys().map(k => { const v = shoalMon.vehicle(k), d = window.devicePixelRatio || 1;
              const p = g.getImageData(Math.round(v.screen[0] * d), Math.round(v.screen[1] * d), 1, 1).data;
              return [v.name, p[0], p[1], p[2]]; }); })()""")
        drawn = [n for n, r, g, b in px if (g > 150 and r < 150) or (b > 200 and r < 150) or r > 200]
        check(len(drawn) == 5, f"a glyph is drawn at each vehicle's map position ({px})")

        # 3. Select the lead by clicking its glyph; a route of two points ahead of it.
        rect = browser.js("(() => { const r = document.getElementById('map').getBoundingClientRect();"
                          " return [r.left, r.top]; })()")
        lead_key = browser.js("shoalMon.keys().find(k => shoalMon.nameOf(k) === 'lead')")
        v = browser.js(f"shoalMon.vehicle({lead_key})")
        browser.click(rect[0] + v["screen"][0], rect[1] + v["screen"][1])
        sel = browser.wait_for(f"shoalMon.state.selected === {lead_key}", 2.0)
        check(bool(sel), "a click on its glyph selects the lead")
        browser.js("document.getElementById('route').click()")
        v = browser.js(f"shoalMon.vehicle({lead_key})")
        heading = v["heading"]
        import math
        pts = []
        for d in (40.0, 80.0):
            n, e = v["north"] + d * math.cos(heading), v["east"] + d * math.sin(heading)
            sx, sy = browser.js(f"shoalMon.toScreen({n}, {e})")
            browser.click(rect[0] + sx, rect[1] + sy)
        pts = browser.js("shoalMon.state.route")  # where the page put the clicks, north, east
        nroute = len(pts or [])
        check(nroute == 2, f"two clicks on the map make a two-point route ({nroute})")
        browser.js("document.getElementById('sendroute').click()")
        ans = browser.wait_for(
            "(() => { const a = document.getElementById('answer').textContent;"
            " return /applied/.test(a) ? a : ''; })()", 8.0)
        check(bool(ans), f"the page shows the fleet's answer: {ans!r}")

        # 4. An invalid depth is refused, with the reason on the page.
        browser.js("document.getElementById('depth').value = '5000';"
                   "document.querySelector('button[data-set=depth]').click()")
        bad = browser.wait_for(
            "(() => { const a = document.getElementById('answer');"
            " return /refused/.test(a.textContent) && /bad/.test(a.className) ? a.textContent : ''; })()", 5.0)
        check(bool(bad) and "1000" in (bad or ""), f"a depth of 5000 m is refused and the page says why: {bad!r}")

        # 2. The survey's waypoint events in the log.
        wp = browser.wait_for("shoalMon.state.events.filter(e => e.kind === 'waypoint' &&"
                              " !/commanded/.test(e.text)).length", 30.0)
        check(bool(wp), f"the event log shows the survey's waypoint events ({wp})")
        log_text = browser.js("document.getElementById('events').textContent")
        check("waypoint" in (log_text or ""), "and they are in the page's event table")

        # 5. After the run: parked vehicles where state.csv left them; STALE.
        run.wait(timeout=60)
        stale = browser.wait_for("/STALE/.test(document.getElementById('status').textContent)", 10.0)
        check(bool(stale), "the page says the fleet stopped publishing (STALE)")
        last, at = {}, {}
        t_page = browser.js("shoalMon.state.time")
        with open(f"{tmp}/out/state.csv") as f:
            for row in csv.DictReader(f):
                last[int(row["id"])] = row
                if abs(float(row["t_s"]) - t_page) < 1e-6:
                    at[int(row["id"])] = row
        nav_checked = 0
        for vid in range(5):
            key = browser.js(f"shoalMon.keyOf(shoalMon.state.fleets[0], {vid})")
            pv = browser.js(f"shoalMon.vehicle({key})")
            row = last[vid]
            if int(row["state"]) != 1:  # the commanded lead loiters: it is not parked
                continue
            sx, sy = browser.js(f"shoalMon.toScreen({float(row['x_m'])}, {float(row['y_m'])})")
            err = math.hypot(sx - pv["screen"][0], sy - pv["screen"][1])
            scale = browser.js("shoalMon.state.view.scale")
            check(err <= 1.0, f"{pv['name']}: map position within one pixel of state.csv's last "
                              f"({err:.3f} px at {scale:.3f} px/m)")
            if vid < 2:  # the survey group navigates by dead reckoning
                nav_checked += 1
                r = at.get(vid)
                want = math.hypot(float(r["est_x_m"]) - float(r["x_m"]),
                                  float(r["est_y_m"]) - float(r["y_m"])) if r else float("nan")
                sig = float(r["nav_sigma_m"]) if r else float("nan")
                got_e, got_s = pv.get("navErr"), pv.get("navSigma")
                check(got_e is not None and got_s is not None and abs(got_e - want) < 1.5e-3 and
                      abs(got_s - sig) < 6e-4 and sig > 0,
                      f"{pv['name']}: navigation error {got_e} +- {got_s} m is state.csv's at "
                      f"t = {t_page} s: {want:.6f} +- {sig:.6f} m")
            else:
                check(pv.get("navErr") is None, f"{pv['name']}: on the truth, no navigation error")
        check(nav_checked == 2, f"both survey vehicles parked, their navigation compared ({nav_checked})")
        cells = browser.js("Array.from(document.querySelectorAll('#table tbody tr')).map("
                           "tr => [tr.cells[0].textContent, tr.cells[8].textContent])")
        shown = {n: t for n, t in (cells or [])}
        check(all(re.fullmatch(r"\d+\.\d\d ± \d+\.\d\d", shown.get(n, "")) for n in NAMES[:2]) and
              all(shown.get(n) == "—" for n in NAMES[2:]),
              f"the table's nav err column: 'E ± S' for the survey group, '—' on the truth ({shown})")
        browser.screenshot(out_png)
        check(os.path.getsize(out_png) > 10000, f"screenshot saved: {out_png}")
    finally:
        if browser:
            browser.close()
        for p in procs:
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
    # 3, at the end: the commanded route's waypoints reached, in events.csv.
    ev = open(f"{tmp}/out/events.csv").read().splitlines()
    lead_wp = [l for l in ev if ",2,lead,waypoint_reached," in l and "commanded waypoint" in l]
    check(len(lead_wp) == 2, f"events.csv: the lead reached both commanded waypoints ({lead_wp})")
    for k, l in enumerate(lead_wp[:2]):
        xy = re.search(r"x (-?[\d.]+) y (-?[\d.]+)", l)
        want = pts[k]
        check(xy and abs(float(xy.group(1)) - want[0]) < 0.1 and abs(float(xy.group(2)) - want[1]) < 0.1,
              f"commanded waypoint {k + 1} is the clicked point ({l.split(',', 4)[-1]} vs {want[0]:.1f}, {want[1]:.1f})")
    shutil.rmtree(tmp, ignore_errors=True)
    finish()


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # a broken step is a failure with its reason, never a hang
        print(f"  FAIL: {type(e).__name__}: {e}")
        failures += 1
        finish()
