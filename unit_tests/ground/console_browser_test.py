#!/usr/bin/python3
"""gnd serve in a real browser (Debian's headless chromium) against a SIL flight.

   console_browser_test.py SOURCE_ROOT BUILD_DIR

Flies landing_a in real time on its own ports with the console's extra telemetry routes,
serves the console, and checks in the page: telemetry updates, a CI.NOOP sent from the
command form is ACCEPTED (and logged with its operator), ten POSE.STATE fields plot every
point the server received, the camera panel shows a downlinked frame, no console errors, no
byte of the command key in anything served; then floods the server with 100,000 datagrams
next to a stalled stream and checks its memory stays bounded and the drops are counted and
shown. Measures page-ready time and datagram-to-page latency. Screenshots and a results JSON
go to BUILD_DIR/console_test/."""
import json
import os
import re
import shutil
import signal
import socket
import statistics
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Browser  # noqa: E402

ROOT, BUILD = sys.argv[1], sys.argv[2]
OUT = os.path.join(BUILD, "console_test")
os.makedirs(OUT, exist_ok=True)
WORK = tempfile.mkdtemp(prefix="console_test_")
BASE = 43000 + (os.getpid() % 200) * 20
CMD_PORT, TLM_PORT, HTTP_PORT = BASE + 1, BASE + 2, BASE + 3
# The console's routes on top of the shipped ones: pose at 50 Hz (the ten plotted fields),
# autonomy status and touchdown status for the mission panel and the map.
ROUTES = [("0x0801", "0.0"), ("0x0891", "0.0"), ("0x0842", "0.0"), ("0x0841", "10.0"), ("0x0821", "50.0"),
          ("0x0851", "10.0"), ("0x0871", "5.0"), ("0x0861", "10.0")]
PLOT_FIELDS = ["position_m[0]", "position_m[1]", "position_m[2]", "velocity_mps[0]", "velocity_mps[1]",
               "velocity_mps[2]", "quat_wxyz[0]", "quat_wxyz[1]", "quat_wxyz[2]", "quat_wxyz[3]"]
procs = []
results = {}
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def sed(path, pattern, repl):
    with open(path) as f:
        text = f.read()
    new = re.sub(pattern, repl, text, flags=re.M)
    if new == text:
        raise RuntimeError("%s: no line matches %s" % (path, pattern))
    with open(path, "w") as f:
        f.write(new)


def prepare_tables():
    tables = os.path.join(WORK, "tables")
    shutil.copytree(os.path.join(ROOT, "tables"), tables)
    sed(os.path.join(tables, "ci.toml"), r"^port = .*", "port = %d" % CMD_PORT)
    sed(os.path.join(tables, "ci.toml"), r"^counter_file = .*", 'counter_file = "%s/ci_counter"' % WORK)
    to = os.path.join(tables, "to.toml")
    sed(to, r"^ground_port = .*", "ground_port = %d" % TLM_PORT)
    sed(to, r"^route_mids .*", "route_mids = [%s]" % ", ".join(r[0] for r in ROUTES))
    sed(to, r"^route_max_rate_hz .*", "route_max_rate_hz = [%s]" % ", ".join(r[1] for r in ROUTES))
    sed(os.path.join(tables, "logger.toml"), r"^root_dir = .*", 'root_dir = "%s/logs"' % WORK)
    return tables


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


def telemetry_packet(mid, size, seq):
    """A well-formed CCSDS telemetry packet of `size` bytes (zero payload)."""
    hdr = struct.pack(">HHH", mid & 0x07FF | 0x0800, 0xC000 | (seq & 0x3FFF), size - 7)
    return hdr + bytes(size - 6)


def start(args, log, env, cwd=None):
    f = open(os.path.join(WORK, log), "w")
    p = subprocess.Popen(args, stdout=f, stderr=subprocess.STDOUT, env=env, cwd=cwd or ROOT)
    procs.append(p)
    return p


def wait_log(log, pattern, timeout_s, proc):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        with open(os.path.join(WORK, log)) as f:
            if re.search(pattern, f.read()):
                return True
        if proc.poll() is not None:
            return False
        time.sleep(0.05)
    return False


def main():
    if not os.path.exists("/usr/bin/chromium"):
        print("FAIL chromium is not installed (make deps installs Debian's chromium)")
        return 1
    env = dict(os.environ, QUADFSW_KEY_FILE=os.path.join(WORK, "dev.key"))
    env.pop("GND_LISTEN_ADDRESS", None)
    tables = prepare_tables()
    gnd = os.path.join(BUILD, "bin", "gnd")
    # An access token (required beyond loopback; here on loopback to exercise it).
    token = "console-test-" + os.urandom(12).hex()
    with open(os.path.join(WORK, "token"), "w") as f:
        f.write(token + "\n")
    refused = subprocess.run([gnd, "serve", "--bind", "0.0.0.0", "--port", str(HTTP_PORT), "--tlm-port", str(TLM_PORT)],
                             capture_output=True, text=True, timeout=30, env=env)
    check(refused.returncode == 2 and "--allow-remote" in refused.stderr,
          "serving beyond loopback needs --allow-remote (exit %d)" % refused.returncode)
    serve = start([gnd, "serve", "--port", str(HTTP_PORT), "--token-file", os.path.join(WORK, "token"), "--tlm-port", str(TLM_PORT), "--cmd-port", str(CMD_PORT),
                   "--counter-file", os.path.join(WORK, "gnd_counter"), "--command-log",
                   os.path.join(WORK, "commands.log"), "--duration", "170",
                   # A smaller queue than the default, so the stalled stream of the flood check
                   # overflows before cpp-httplib's 5 s write timeout closes it.
                   "--queue-depth", "2048",
                   # A global option after the subcommand: the confirmation timeout of the
                   # console's commands, generous for a loaded machine.
                   "--timeout", "10"], "serve.log", env)
    if not check(wait_log("serve.log", r"console on http", 20, serve), "gnd serve starts"):
        return 1
    # In the test's folder: EXEC.TABLE_DUMP writes into ./dump (a SIL run takes no --table-dump-dir).
    fsw = start([os.path.join(BUILD, "bin", "fsw"), "--scenario", os.path.join(ROOT, "tables/scenarios/landing_a.toml"),
                 "--tables", tables, "--realtime", "--quiet"], "fsw.log", env, cwd=WORK)
    browser = Browser()
    url = "http://127.0.0.1:%d/" % HTTP_PORT
    try:
        url = "http://127.0.0.1:%d/" % HTTP_PORT
        import urllib.error
        import urllib.request

        def http_status(path, data=None, headers=None):
            try:
                urllib.request.urlopen(urllib.request.Request(url + path, data=data, headers=headers or {}), timeout=10)
                return 200
            except urllib.error.HTTPError as e:
                return e.code
        check(http_status("") == 401 and http_status("api/stream") == 401 and
              http_status("api/status", headers={"Authorization": "Bearer " + token}) == 200,
              "without the access token nothing is served (401); with it, it is")
        browser.navigate(url + "?token=" + token)
        ready = browser.wait_for("window.gnd && window.gnd.ready && window.gnd.readyMs", 30)
        results["page_ready_ms"] = ready
        check(bool(ready), "page ready (stream open) after %s ms" % (round(ready) if ready else None))

        # Telemetry updates on the page: CI.HK's receive count moves and its card shows it.
        c0 = browser.wait_for("window.gnd.C.latest['CI.HK'] && window.gnd.C.latest['CI.HK'].c", 30)
        c1 = browser.wait_for("(window.gnd.C.latest['CI.HK'].c > %d) && window.gnd.C.latest['CI.HK'].c" % (c0 or 0), 10)
        card = browser.evaluate("(() => { const k = window.gnd.C.cards['CI.HK']; return k && k.card.isConnected ? k.age.textContent : ''; })()")
        check(bool(c0) and bool(c1) and card.startswith("x"), "telemetry updates on the page (CI.HK x%s -> x%s, card '%s')" % (c0, c1, card))

        # Ten POSE.STATE fields plotted live.
        browser.evaluate("window.__fields = %s" % json.dumps(PLOT_FIELDS))
        browser.wait_for("window.gnd.C.latest['POSE.STATE']", 20)
        added = browser.evaluate("""(() => { const box = document.getElementById('plot-add'); let n = 0;
            for (const f of window.__fields) { box.value = 'POSE.STATE.' + f; box.dispatchEvent(new Event('change')); }
            return window.gnd.C.plot.series.length; })()""")
        check(added == 10, "ten fields added to the plot (%s)" % added)

        # A NOOP from the form, confirmed.
        browser.evaluate("""(() => { const op = document.getElementById('operator'); op.value = 'browser-test';
            op.dispatchEvent(new Event('change')); const n = document.getElementById('cmd-name'); n.value = 'CI.NOOP';
            n.dispatchEvent(new Event('input')); document.getElementById('cmd-send').click(); return 1; })()""")
        verdict = browser.wait_for("(() => { const li = document.querySelector('#cmd-log li.st-ACCEPTED, #cmd-log li.st-REJECTED, #cmd-log li.st-NOT\\\\.CONFIRMED, #cmd-log li.st-FAILED, #cmd-log li.st-NOT\\\\.SENT'); return li ? li.textContent : ''; })()", 25)
        check(bool(verdict) and " ACCEPTED " in verdict, "CI.NOOP from the form: %s" % verdict)
        with open(os.path.join(WORK, "commands.log")) as f:
            log = f.read()
        check(re.search(r"Z  id=\d+  who=\"browser-test @127\.0\.0\.1\"  CI\.NOOP  ACCEPTED", log) is not None,
              "command log names who and when: %s" % log.strip().splitlines()[-1:])

        # A table dump from the Tables form: confirmed, and the file is written on the flight side.
        browser.evaluate("""(() => { document.getElementById('tbl-action').value = 'dump';
            document.getElementById('tbl-app').value = 'to'; document.getElementById('tbl-file').value = '';
            document.querySelector('#tbl-form button').click(); return 1; })()""")
        dump = browser.wait_for("(() => { const li = [...document.querySelectorAll('#cmd-log li')].find((l) => l.textContent.includes('table dump to') && !l.className.includes('SENDING')); return li ? li.textContent : ''; })()", 25)
        check(bool(dump) and " ACCEPTED " in dump and os.path.exists(os.path.join(WORK, "dump", "to.toml")),
              "table dump from the Tables form: %s" % dump)

        # Plot points: every POSE.STATE message the page received is a point of each series,
        # and the page received what the server did (no stream drops).
        # On a loaded machine the page may lag the server by a few seconds: wait for it to
        # catch up with the count the server had (drops would keep it short for ever).
        time.sleep(5)
        server_count = browser.evaluate("(async () => (await (await fetch('/api/status')).json()).counts['POSE.STATE'])()")
        browser.wait_for("window.gnd.received[window.gnd.C.byName['POSE.STATE'].mid] >= %d" % server_count, 20)
        plot = browser.evaluate("""(() => {
            const mid = window.gnd.C.byName['POSE.STATE'].mid, got = window.gnd.received[mid];
            return { server: %d, page: got, drops: window.gnd.C.status.drops,
                     series: window.gnd.C.plot.series.map((x) => [x.ring.total, got - x.startCount]) }; })()""" % server_count)
        results["plot"] = plot
        pts_ok = all(t == expect and t > 0 for t, expect in plot["series"])
        check(pts_ok and plot["page"] >= plot["server"] and plot["drops"] == 0,
              "ten plotted fields: %s points each, none dropped (server %s, page %s POSE.STATE, stream drops %s)" %
              ([t for t, _ in plot["series"]][:1], plot["server"], plot["page"], plot["drops"]))

        # The camera panel shows a downlinked frame.
        frame = browser.wait_for("(() => { const i = document.getElementById('cam-img'); return i.complete && i.naturalWidth > 0 ? i.naturalWidth + 'x' + i.naturalHeight + ' ' + document.getElementById('cam-info').textContent : ''; })()", 45)
        check(bool(frame), "camera panel shows a frame: %s" % frame)
        browser.wait_for("window.gnd.C.map.waypoints.n > 3", 20)
        time.sleep(1.5)
        browser.screenshot(os.path.join(OUT, "console.png"))

        for key in ("latencyMs", "arrivalMs"):
            lat = sorted(browser.evaluate("window.gnd.%s.slice()" % key) or [])
            if lat:
                results[key] = {"n": len(lat), "p50": round(lat[len(lat) // 2], 1),
                                "p95": round(lat[int(len(lat) * 0.95)], 1), "max": round(lat[-1], 1)}
        results["load_average"] = os.getloadavg()[0]
        check("latencyMs" in results, "datagram-to-page latency measured: on the page %s, in the script %s (load %.1f)" %
              (results.get("latencyMs"), results.get("arrivalMs"), results["load_average"]))

        # The command key never reaches the browser: nothing served contains it.
        with open(env["QUADFSW_KEY_FILE"]) as f:
            key_hex = [l.split()[1].lower() for l in f if l.strip() and not l.startswith("#")][0]
        served = browser.evaluate("""(async () => { let all = document.documentElement.outerHTML;
            for (const u of ['/', '/console.js', '/plots.js', '/panels.js', '/console.css', '/api/dict', '/api/snapshot', '/api/status'])
              all += await (await fetch(u)).text();
            return all.toLowerCase(); })()""")
        check(key_hex not in served and key_hex[:16] not in served, "no part of the command key in the page or the API")

        # A request from elsewhere (no console header) cannot command, even with the token.
        foreign = http_status("api/cmd", data=b"operator=x&name=CI.NOOP", headers={"Authorization": "Bearer " + token})
        check(foreign == 403, "a POST without the console's header is refused (%s)" % foreign)

        # Flood: 100,000 datagrams while a second stream is open and never read.
        stalled = socket.create_connection(("127.0.0.1", HTTP_PORT))
        stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        stalled.sendall(("GET /api/stream HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer %s\r\n\r\n" % token).encode())
        time.sleep(0.5)
        rss_before = rss_kb(serve.pid)
        before = browser.evaluate("(async () => await (await fetch('/api/status')).json())()")
        tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        pkt = [telemetry_packet(0x0880, 128, i) for i in range(64)]
        t0 = time.time()
        for i in range(100000):
            while True:
                try:
                    tx.sendto(pkt[i % 64], ("127.0.0.1", TLM_PORT))
                    break
                except BlockingIOError:
                    time.sleep(0.001)
        flood_s = time.time() - t0
        # On a loaded machine gnd may still be draining its socket after the last send: wait
        # (bounded) until every flood datagram is read or counted as a socket drop.
        status_js = "(async () => await (await fetch('/api/status')).json())()"
        deadline = time.time() + 30
        while True:
            time.sleep(1)
            status = browser.evaluate(status_js)
            done = (status["datagrams"] - before["datagrams"]) + (status["kernel_drops"] - before["kernel_drops"])
            if done >= 100000 or time.time() > deadline:
                break
        rss_after = rss_kb(serve.pid)
        results["flood"] = {"datagrams": 100000, "send_s": round(flood_s, 2), "rss_before_kb": rss_before,
                            "rss_after_kb": rss_after, "peak_kb": status["peak_kb"], "drops_total": status["drops_total"],
                            "kernel_drops": status["kernel_drops"],
                            "server_datagrams": status["datagrams"]}
        # Every flood datagram is either read by gnd or counted as dropped by the kernel; what
        # gnd read past a full stream queue is counted as a stream drop. Both are on the page.
        accounted = (status["datagrams"] - before["datagrams"]) + (status["kernel_drops"] - before["kernel_drops"])
        # The counters keep moving (the stalled stream still drops live telemetry): the page
        # must show non-zero counts where the server has them.
        shown = browser.wait_for("""(() => { const t = document.getElementById('stats').textContent;
            return (%s ? /all consoles [1-9]/.test(t) : true) && (%s ? /socket [1-9]/.test(t) : true) ? t : ''; })()""" %
                                 ("true" if status["drops_total"] else "false", "true" if status["kernel_drops"] else "false"), 5)
        results["flood"]["accounted"] = accounted
        check(rss_after - rss_before < 64 * 1024 and accounted >= 100000 and
              status["drops_total"] + status["kernel_drops"] > 0 and bool(shown),
              "100,000-datagram flood: server RSS %d -> %d kB (peak %d); %d read + dropped by the socket; %d stream "
              "drops and %d socket drops counted and shown" %
              (rss_before, rss_after, status["peak_kb"], accounted, status["drops_total"], status["kernel_drops"]))
        stalled.close()
        browser.screenshot(os.path.join(OUT, "console_after_flood.png"))
        check(not browser.errors, "no console errors (%s)" % browser.errors[:3])
    finally:
        browser.close()
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        results["failures"] = failures
        with open(os.path.join(OUT, "results.json"), "w") as f:
            json.dump(results, f, indent=2)
        with open(os.path.join(WORK, "serve.log")) as f:
            print("gnd serve:", f.read().strip().splitlines()[-1:])
    print("results in %s: %s" % (OUT, json.dumps(results)))
    return 1 if failures else 0


if __name__ == "__main__":
    try:
        rc = main()
    finally:
        shutil.rmtree(WORK, ignore_errors=True)
    sys.exit(rc)
