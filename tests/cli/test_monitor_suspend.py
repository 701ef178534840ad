#!/usr/bin/env python3
"""test_monitor_suspend.py — Ctrl-Z in `shoal monitor`'s terminal view gives the terminal back,
and `fg` takes it again.

An interactive dash (job control on, no line editing: dash leaves the terminal's settings as a
stopped job left them, so what is seen is the monitor's doing) in a tmux pane of 100 x 30 runs
`shoal monitor --domain 218 --timeout 60` (no fleet on that domain: the view says it is waiting).
Checks:
  1. the view is up: the help line on the screen, the pane in the alternate screen with the
     cursor hidden, and the pane's terminal in raw mode (no ICANON, no ECHO);
  2. Ctrl-Z: the monitor is stopped (state T in /proc), the pane is back on the shell's screen
     (tmux's alternate_on 0) with the cursor shown (cursor_flag 1), and the terminal's ICANON and
     ECHO are set again;
  3. `fg` (SIGCONT): the alternate screen again, the view redrawn (its help line), the terminal raw
     again, and keys work (`q` ends the monitor; its status, read by `echo $?` after it, is 0).
Bounded: every wait has a deadline, the tmux server is killed at the end whatever happened. DDS:
shoal's embedded loopback configuration (CYCLONEDDS_URI removed), domain 218, which no other test
uses.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import termios
import time

DOMAIN = 218
failures = 0


def check(ok, what, got=""):
    global failures
    print(("ok   " if ok else "FAIL ") + what + ("" if ok else f"\n     got:\n{got}"))
    if not ok:
        failures += 1


def main():
    cli = os.environ.get("SHOAL_CLI")
    if not cli:
        print("SHOAL_CLI is not set (run through ctest)")
        return 1
    tmux_bin, dash = shutil.which("tmux"), shutil.which("dash")
    if not tmux_bin or not dash:
        print("tmux and dash are needed (scripts/deps.sh installs tmux; dash is Debian's sh)")
        return 1
    cli = os.path.abspath(cli)
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    env["TERM"] = "xterm-256color"
    tmp = tempfile.mkdtemp(prefix="shoal-tstp-")
    sock = os.path.join(tmp, "tmux.sock")

    def tmux(*args, check_rc=True):
        return subprocess.run([tmux_bin, "-S", sock, "-f", "/dev/null", *args], env=env,
                              capture_output=True, text=True, timeout=10, check=check_rc)

    def screen():
        r = tmux("capture-pane", "-p", "-t", "sh", check_rc=False)
        return r.stdout if r.returncode == 0 else ""

    def pane(fmt):
        r = tmux("display-message", "-p", "-t", "sh", fmt, check_rc=False)
        return r.stdout.strip() if r.returncode == 0 else ""

    def wait_for(pred, seconds):
        end = time.monotonic() + seconds
        got = pred()
        while not got[0] and time.monotonic() < end:
            time.sleep(0.1)
            got = pred()
        return got

    def monitor_pid():
        """The monitor: the pane's shell's child running the shoal program."""
        shell = pane("#{pane_pid}")
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            try:
                stat = open(f"/proc/{d}/stat").read()
                exe = os.readlink(f"/proc/{d}/exe")
            except OSError:
                continue
            ppid = stat.rsplit(")", 1)[1].split()[1]
            if ppid == shell and exe == cli:
                return d
        return None

    def proc_state(pid):
        try:
            return open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0]
        except OSError:
            return "(gone)"

    def lflag():
        """The pane terminal's local modes, read from outside (tcgetattr on its tty); None when
        the pane is gone (a shell that read end-of-file from a terminal left raw, VMIN 0,
        exits, and its pane with it)."""
        try:
            fd = os.open(pane("#{pane_tty}"), os.O_RDWR | os.O_NOCTTY)
        except OSError:
            return None
        try:
            return termios.tcgetattr(fd)[3]
        finally:
            os.close(fd)

    def cooked():
        f = lflag()
        return f is not None and (f & termios.ICANON) != 0 and (f & termios.ECHO) != 0

    def raw():
        f = lflag()
        return f is not None and (f & termios.ICANON) == 0 and (f & termios.ECHO) == 0

    try:
        status = os.path.join(tmp, "mon.rc")
        # the prompt "$ ", no start-up file
        tmux("new-session", "-d", "-s", "sh", "-x", "100", "-y", "30",
             f"env PS1='$ ' ENV=/dev/null {dash} -i")
        ok, s = wait_for(lambda: ("$" in screen(), screen()), 10)
        check(ok, "the interactive shell's prompt", s)
        tmux("send-keys", "-t", "sh", "-l",
             f"{cli} monitor --domain {DOMAIN} --timeout 60", check_rc=False)
        tmux("send-keys", "-t", "sh", "Enter", check_rc=False)

        # 1. the view is up
        ok, s = wait_for(lambda: ("keys:" in screen() and pane("#{alternate_on}") == "1" and
                                  raw(), screen()), 15)
        check(ok, "the view: its help line, the alternate screen, the terminal raw", s)
        check(pane("#{cursor_flag}") == "0", "the cursor is hidden while the view is up",
              pane("#{cursor_flag}"))
        pid = monitor_pid()
        check(pid is not None, "the monitor's process is found", "")

        # 2. Ctrl-Z
        tmux("send-keys", "-t", "sh", "C-z", check_rc=False)
        ok, st = wait_for(lambda: (proc_state(pid) == "T", proc_state(pid)), 5)
        check(ok, "Ctrl-Z stops the monitor (state T)", st)
        ok, a = wait_for(lambda: (pane("#{alternate_on}") == "0", pane("#{alternate_on}")), 5)
        check(ok, "stopped: the pane is back on the shell's screen (alternate_on 0)", a)
        check(pane("#{cursor_flag}") == "1", "stopped: the cursor is shown",
              pane("#{cursor_flag}"))
        ok = cooked()
        check(ok, "stopped: the terminal has ICANON and ECHO again", str(lflag()))
        ok, s = wait_for(lambda: ("Stopped" in screen(), screen()), 5)
        check(ok, "the shell says the job stopped", s)

        # 3. fg: SIGCONT, the view again
        tmux("send-keys", "-t", "sh", "-l", "fg", check_rc=False)
        tmux("send-keys", "-t", "sh", "Enter", check_rc=False)
        ok, st = wait_for(lambda: (proc_state(pid) in ("S", "R"), proc_state(pid)), 5)
        check(ok, "fg continues the monitor", st)
        ok, s = wait_for(lambda: (pane("#{alternate_on}") == "1" and "keys:" in screen() and
                                  "waiting for states" in screen() and raw(), screen()), 5)
        check(ok, "continued: the alternate screen, the view redrawn, the terminal raw", s)
        check(pane("#{cursor_flag}") == "0", "continued: the cursor hidden again",
              pane("#{cursor_flag}"))
        tmux("send-keys", "-t", "sh", "q", check_rc=False)
        ok, st = wait_for(lambda: (proc_state(pid) == "(gone)", proc_state(pid)), 5)
        check(ok, "q ends the monitor", st)
        # fg's status is the job's (a list after the command would have run at the stop)
        tmux("send-keys", "-t", "sh", "-l", f"echo $? > {status}", check_rc=False)
        tmux("send-keys", "-t", "sh", "Enter", check_rc=False)
        ok, rc = wait_for(lambda: (os.path.exists(status) and
                                   open(status).read().strip() != "",
                                   open(status).read().strip() if os.path.exists(status)
                                   else "(still running)"), 5)
        check(ok and rc == "0", "its exit status is 0", rc)
        ok, a = wait_for(lambda: (pane("#{alternate_on}") == "0" and cooked(),
                                  pane("#{alternate_on}")), 5)
        check(ok, "after q: the shell's screen, the terminal cooked", a)
    finally:
        subprocess.run([tmux_bin, "-S", sock, "kill-server"], env=env, capture_output=True,
                       timeout=10)
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"tests/cli/test_monitor_suspend.py: {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
