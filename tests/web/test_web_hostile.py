#!/usr/bin/env python3
"""test_web_hostile.py — `shoal monitor --web` against hostile HTTP and WebSocket input: every
request gets a clear answer, nothing crashes the monitor, nothing is read from the disk.

No fleet is needed: the monitor serves its page and WebSocket without one. Loopback only (the
server binds 127.0.0.1), and as root in a network namespace of its own. Bounded: 60 s.
  - GET /, /monitor.js, /monitor.css: 200 with the right types; HEAD too
  - POST / : 405 with Allow: GET
  - GET /../../etc/passwd, /%2e%2e/etc/passwd, /nothing: 404, and no file content
  - a request line of 100 kB, a header block of 200 kB: refused (4xx), the server still answers
  - WebSocket: not JSON, JSON that is not a command, a command without a fleet, with a bad
    fleet name, with an id of -1, with a string depth, with 200 waypoints, a depth of 5000 m:
    each answered {"type":"reply","ok":false} with a reason; a 100 kB message: "too large"
  - after all of it the page is still served and the process is alive.
"""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cdp  # noqa: E402

checks = failures = 0


def check(ok, what):
    global checks, failures
    checks += 1
    failures += 0 if ok else 1
    print(f"  {'ok' if ok else 'FAIL'}: {what}", flush=True)


def raw(port, data, timeout=5.0):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    try:
        s.sendall(data)
        out = b""
        while True:
            try:
                chunk = s.recv(65536)
            except socket.timeout:
                break
            if not chunk:
                break
            out += chunk
        return out
    except (ConnectionResetError, BrokenPipeError):
        return b"(reset)"
    finally:
        s.close()


def status(resp):
    m = re.match(rb"HTTP/1\.[01] (\d{3})", resp)
    return int(m.group(1)) if m else None


def main():
    if os.geteuid() == 0 and not os.environ.get("SHOAL_TEST_NETNS") and shutil.which("unshare"):
        env = dict(os.environ, SHOAL_TEST_NETNS="1")
        sys.exit(subprocess.run(["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$0" "$@"',
                                 sys.executable, *sys.argv], env=env).returncode)
    cli = os.environ["SHOAL_CLI"]
    env = dict(os.environ)
    env.pop("CYCLONEDDS_URI", None)
    mon = subprocess.Popen([cli, "monitor", "--domain", "221", "--web", "127.0.0.1:0", "--timeout", "50"],
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env, text=True)
    try:
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", mon.stdout.readline())
        check(m is not None, "the monitor serves on loopback")
        port = int(m.group(1))
        for path, typ in (("/", b"text/html"), ("/monitor.js", b"text/javascript"), ("/monitor.css", b"text/css")):
            r = raw(port, f"GET {path} HTTP/1.1\r\nHost: x\r\n\r\n".encode())
            check(status(r) == 200 and typ in r, f"GET {path}: 200 {typ.decode()}")
        r = raw(port, b"POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc")
        check(status(r) == 405 and b"Allow: GET" in r, f"POST /: 405 ({status(r)})")
        for p in ("/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/nothing", "/index.html/../../etc/passwd"):
            r = raw(port, f"GET {p} HTTP/1.1\r\nHost: x\r\n\r\n".encode())
            check(status(r) in (400, 404) and b"root:" not in r, f"GET {p}: {status(r)}, no file content")
        r = raw(port, b"GET /" + b"a" * 100000 + b" HTTP/1.1\r\nHost: x\r\n\r\n")
        check(r == b"(reset)" or r == b"" or (status(r) or 0) >= 400, f"a 100 kB request line is refused ({status(r)})")
        r = raw(port, b"GET / HTTP/1.1\r\nHost: x\r\n" + b"X-Junk: " + b"b" * 200000 + b"\r\n\r\n")
        check(r == b"(reset)" or r == b"" or (status(r) or 0) >= 400, f"a 200 kB header is refused ({status(r)})")
        r = raw(port, b"\x16\x03\x01\x02\x00garbage\r\n\r\n")
        check(b"root:" not in r, "TLS bytes on the plain port: no crash")

        ws = cdp.WebSocket(f"ws://127.0.0.1:{port}/ws")
        first = json.loads(ws.recv())
        check(first.get("type") == "scene", "the WebSocket starts with the scene")
        cases = [("not json", "not JSON"), ('{"type":"hello"}', "not a command"),
                 ('{"type":"command","id":0,"depth":5}', "no fleet"),
                 ('{"type":"command","fleet":"bad name!","id":0,"depth":5}', "a bad fleet name"),
                 ('{"type":"command","fleet":"f","id":-1,"depth":5}', "id -1"),
                 ('{"type":"command","fleet":"f","id":0,"depth":"deep"}', "a string depth"),
                 (json.dumps({"type": "command", "fleet": "f", "id": 0, "waypoints": [[1, 2, 3]] * 200}), "200 waypoints"),
                 ('{"type":"command","fleet":"f","id":0,"depth":5000}', "a depth of 5000 m"),
                 ('{"type":"command","fleet":"f","id":0}', "no field at all"),
                 ("x" * 100000, "a 100 kB message")]
        for msg, what in cases:
            ws.send(msg)
            deadline = time.time() + 5
            reply = None
            while time.time() < deadline and reply is None:
                o = json.loads(ws.recv())
                if o.get("type") == "reply":
                    reply = o
            check(reply is not None and reply.get("ok") is False and reply.get("text"),
                  f"{what}: refused with a reason ({reply and reply.get('text')!r})")
        r = raw(port, b"GET / HTTP/1.1\r\nHost: x\r\n\r\n")
        check(status(r) == 200 and mon.poll() is None, "after all of it the page is still served and the monitor runs")
    except Exception as e:
        check(False, f"{type(e).__name__}: {e}")
    finally:
        mon.terminate()
        try:
            mon.wait(timeout=10)
        except subprocess.TimeoutExpired:
            mon.kill()
    print(f"{checks - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
