"""The time per part of ``ridebio reproduce``: wall, CPU of the process and its ended workers,
and the cores' busy fraction, measured against work whose CPU time is known."""
import multiprocessing
import os
import time

from ridebio.paper import Reproduction, section_clock
from ridebio.report import timing_table


def _burn(seconds):
    end = time.process_time() + seconds
    while time.process_time() < end:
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
    # the process's other threads (a test's dask client before) may add a little CPU to either
    assert 0.29 <= busy["cpu_s"] <= 1.5 * busy["wall_s"]
    assert busy["busy_fraction"] == busy["cpu_s"] / (busy["wall_s"] * cores)
    assert waiting["cpu_s"] < 0.1 and waiting["busy_fraction"] < 0.2
    assert two["cpu_s"] >= 1.2          # the ended workers' 2 x 0.6 s are counted


def test_the_report_tables_each_part():
    run = Reproduction("", {}, {}, {}, 0.0, None, None, None,
                       sections={"Fig. 2": {"wall_s": 2.0, "cpu_s": 1.0, "busy_fraction": 0.25}})
    table = timing_table(run)
    assert "| Fig. 2 | 2.0 | 1.0 | 25 % |" in table and f"x {os.cpu_count()} cores" in table
    assert timing_table(Reproduction("", {}, {}, {}, 0.0, None, None, None)) == ""
