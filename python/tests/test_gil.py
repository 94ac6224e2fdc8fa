"""Long calls release the GIL: while one thread runs a simulation, another thread's Python code runs.

Reference: CPython's GIL lets one thread run Python bytecode at a time, and a C call that holds it keeps
every other thread from running until it returns (the interpreter can take the GIL away only between
bytecodes, every 5 ms by default). So if `Robot.simulate` held the GIL, a loop in the main thread could not
run at all between the call's start and its end, apart from the switch intervals at either edge. The test
stamps the loop's progress (at most once per millisecond) and counts the stamps strictly inside the call,
20 ms away from both edges: with the GIL released there are hundreds, with it held there would be none.
"""

import threading
import time

import flexrobot

from conftest import ROBOTS

EDGE = 0.02  # s: beyond the interpreter's 5 ms switch interval at the call's start and end


def test_a_simulation_in_a_thread_lets_python_run_beside_it():
    robot = flexrobot.load(ROBOTS / "paper_rig_roll15.urdf")
    done = threading.Event()
    window = {}

    def run():
        # DOP853 at tight tolerances over 20 s of a ringing beam: a call of some tenths of a second.
        window["start"] = time.perf_counter()
        tr = robot.simulate(20.0, prescribe={"motor": "cycloidal:0.3,1"}, gravity=False,
                            method="dop853", rtol=1e-11)
        window["end"] = time.perf_counter()
        window["t_end"] = tr["t"][-1]
        done.set()

    stamps, last = [], 0.0
    worker = threading.Thread(target=run)
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        if now - last > 1e-3:
            stamps.append(now)
            last = now
    worker.join()
    assert window["t_end"] == 20.0
    start, end = window["start"] + EDGE, window["end"] - EDGE
    assert end - start > 0.05, f"the call took {window['end'] - window['start']:.3f} s: too short to test"
    inside = [s for s in stamps if start < s < end]
    assert len(inside) >= 10, (
        f"the main thread ran {len(inside)} times in the {end - start:.3f} s inside the simulation"
    )
