"""The time per part of ``ridebio reproduce``: wall, CPU of the process and its workers (ended
or still alive), and the cores' busy fraction, measured against work whose CPU time is known."""
import multiprocessing
import os
import time

from ridebio.paper.report import timing_table
from ridebio.paper.reproduction import Reproduction, section_clock


def _burn(seconds):
    """Work ``seconds`` of this thread's CPU time (the process's other threads do not shorten it)."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        pass


def test_cpu_work_waiting_and_workers_are_told_apart():
    sections = {}
    with section_clock(sections, "busy"):
        _burn(0.3)
    with section_clock(sections, "waiting"):
        time.sleep(0.3)
    with section_clock(sections, "two workers"):
        workers = [multiprocessing.get_context("spawn").Process(target=_burn, args=(0.6,)) for _ in range(2)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
    cores = os.cpu_count()
    busy, waiting, two = sections["busy"], sections["waiting"], sections["two workers"]
    # the burn is 0.3 s of this thread's CPU and takes about that long; the process's other threads (a
    # test's dask client before) may add CPU of their own, at most the other cores' over the same wall time
    assert 0.29 <= busy["cpu_s"] <= cores * busy["wall_s"] * 1.05 and busy["cpu_s"] >= 0.9 * busy["wall_s"]
    assert busy["busy_fraction"] == busy["cpu_s"] / (busy["wall_s"] * cores)
    assert waiting["cpu_s"] < 0.1 and waiting["busy_fraction"] < 0.2
    assert two["cpu_s"] >= 1.2          # the ended workers' 2 x 0.6 s are counted


def _ready_burn_wait(ready, start, seconds, done):
    ready.set()
    start.wait(30)
    _burn(seconds)
    done.set()
    time.sleep(60)


def test_workers_alive_before_and_after_the_part_are_counted():
    """A shared cluster's workers start before a part and end after it: their CPU in the part counts."""
    spawn = multiprocessing.get_context("spawn")
    ready, start, done = ([spawn.Event() for _ in range(2)] for _ in range(3))
    workers = [spawn.Process(target=_ready_burn_wait, args=(r, s, 0.6, d)) for r, s, d in zip(ready, start, done)]
    for w in workers:
        w.start()
    try:
        for r in ready:
            assert r.wait(60)            # the interpreters have started: their start-up is not the part's
        sections = {}
        with section_clock(sections, "live workers"):
            for s in start:
                s.set()
            for d in done:
                assert d.wait(30)
        part = sections["live workers"]
        # a live process's CPU time is read in clock ticks (/proc), each of the 2 x 2 readings to a tick
        tick = 1.0 / os.sysconf("SC_CLK_TCK")
        assert 1.2 - 4 * tick <= part["cpu_s"] <= 1.2 + part["wall_s"] + 0.1   # + at most this process's waiting
    finally:
        for w in workers:
            w.kill()
            w.join()


def test_the_report_tables_each_part():
    run = Reproduction("", {}, {}, {}, 0.0, None, None, None,
                       sections={"Fig. 2": {"wall_s": 2.0, "cpu_s": 1.0, "busy_fraction": 0.25}})
    table = timing_table(run)
    assert "| Fig. 2 | 2.0 | 1.0 | 25 % |" in table and f"x {os.cpu_count()} cores" in table
    assert timing_table(Reproduction("", {}, {}, {}, 0.0, None, None, None)) == ""
