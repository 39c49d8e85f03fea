"""Long calls release the GIL, and SIGINT (Ctrl-C) stops them with
KeyboardInterrupt without touching the caller's packings; the module keeps
working afterwards."""

import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np

import silo

# The child runs a call that would take hours, tells the parent it has started,
# and checks what a KeyboardInterrupt left behind.
CHILD = textwrap.dedent("""
    import sys, time
    import numpy as np
    import silo
    what = sys.argv[1]
    p = silo.deposit(300, 10.0, seed=2)
    x, y, s1, meta = p.x.copy(), p.y.copy(), p.s1.copy(), p.metadata
    calls = {
        "tap": lambda: silo.tap(p, 1.5, 10**9),
        "deposit": lambda: silo.deposit(20_000, 100.0, delta=1e-5),
        "discharge": lambda: silo.discharge(big, 2.5, delta=1e-6),
    }
    if what == "discharge":
        big = silo.deposit(3000, 30.0, seed=1)
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        calls[what]()
        print("not interrupted")
        sys.exit(1)
    except KeyboardInterrupt:
        pass
    assert np.array_equal(p.x, x) and np.array_equal(p.y, y) and np.array_equal(p.s1, s1)
    assert p.metadata == meta
    q = silo.tap(p, 1.5, 1)
    assert silo.check(q)["valid"]
    print(f"interrupted after {time.monotonic() - t0:.2f} s", flush=True)
""")


def interrupt_child(what):
    child = subprocess.Popen([sys.executable, "-c", CHILD, what], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    assert child.stdout.readline().strip() == "started"
    # Let the call get going, then Ctrl-C. If the signal were ignored, the call
    # would run for hours and communicate() would time out.
    threading.Event().wait(0.5)
    child.send_signal(signal.SIGINT)
    try:
        out, err = child.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        child.communicate()
        raise
    assert child.returncode == 0, out + err
    assert out.startswith("interrupted after"), out + err


def test_sigint_stops_a_long_tap_series():
    interrupt_child("tap")


def test_sigint_stops_a_long_deposit():
    interrupt_child("deposit")


def test_sigint_stops_a_long_discharge():
    interrupt_child("discharge")


def test_long_calls_release_the_gil(count_ticks):
    p = silo.deposit(300, 10.0, seed=3)
    during = count_ticks(lambda: silo.tap(p, 1.5, 30))  # about a second of C++ work
    # A call holding the GIL would let the counting thread run only at the GIL's
    # switch interval around it; released, it counts all the time.
    assert during > 10_000, during
