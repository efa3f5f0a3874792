"""Soak: a sweep killed again and again at random moments, resumed until complete, ends
with the file an uninterrupted run writes, point for point; every state in between reads.

The study is the default launcher cut short as in tests/conftest.py (SLSQP stopped after
two iterations, the acceleration limit relaxed to 12 g), swept in analysis mode
(`mdo sweep --analysis`: each point one run of the coupled model, trajectory solve
included, about 3 s), so that forty points take a couple of minutes on two workers. It
runs `mdo sweep ... --workers 2` as a subprocess:

1. once uninterrupted: the reference;
2. into another file, SIGKILLing the coordinator or one of its workers (which, seeded
   by numpy.random.default_rng(seed), and after a random delay while a worker runs a
   point), resuming with --resume after each coordinator kill, until the sweep ends;
3. on a Dask cluster on loopback (`dask scheduler` and two `dask worker --no-nanny`
   subprocesses), SIGKILLing one worker while it runs a point: the scheduler gives the
   point to the other worker, and the sweep ends without a resume.

At every state (while a sweep runs, and after each kill) `mdo cases` and `mdo report`
read the file: exit 0, no "damaged". After each kill no process of the sweep is left
(psutil, within LEFTOVER_WAIT s), the stderr of the killed run has no "leaked semaphore"
warning and no temporary point folder of a dead worker is left. The final files equal the
reference: every point's status, objective, largest violation, swept inputs and its
case's design variables and objectives, exactly (the sweep is deterministic).

`python -m benchmarks.soak [--points 40] [--kills 8] [--seed 0] [--no-dask]`
"""

import argparse
import glob
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import psutil

from mdo.recording import case_reader
from mdo.sweep import read_points

ROOT = Path(__file__).resolve().parents[1]
LEFTOVER_WAIT = 15.0  # s for the processes of a killed sweep to end
RUN_TIMEOUT = 1800.0  # s for one sweep process, at most
POINT_FOLDERS = "mdo-sweep-"  # mdo.sweep.point.FOLDER_PREFIX


def reduced_study(folder):
    """The default study cut short (tests/conftest.py's reduced_study) as a file."""
    text = (ROOT / "studies/small_launcher.toml").read_text()
    text = text.replace("maxiter = 150", "maxiter = 2").replace(
        "max_axial_acceleration = { upper = 8.0 }", "max_axial_acceleration = { upper = 12.0 }")
    path = Path(folder) / "reduced.toml"
    path.write_text(text)
    return path


def _environment():
    paths = [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}


def sweep_command(study, points, out, resume=False, scheduler=None):
    """`mdo sweep` of points payloads in analysis mode, on two local workers or Dask."""
    command = [sys.executable, "-m", "mdo.cli", "sweep", str(study), "--analysis", "--quiet",
               "--vary", f"mission.payload_mass=200:600:{points}", "--out", str(out)]
    command += ["--scheduler", scheduler] if scheduler else ["--workers", "2"]
    return command + (["--resume"] if resume else [])


def start(command, log):
    """A subprocess of command, its stderr to the file log."""
    with open(log, "w") as stream:
        return subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=stream,
                                env=_environment())


def read_state(path, folder, counts):
    """`mdo cases` and `mdo report` of the file at path: exit 0 and no "damaged", else an
    AssertionError saying what they printed. A file without a finished point yet is a
    state too: then the commands say so (exit 2) and nothing else."""
    Path(folder).mkdir(exist_ok=True)
    for command in (["cases", str(path)],
                    ["report", str(path), "--html", str(Path(folder) / "state.html")]):
        done = subprocess.run([sys.executable, "-m", "mdo.cli", *command], cwd=ROOT,
                              capture_output=True, text=True, env=_environment())
        text = done.stdout + done.stderr
        empty = done.returncode == 2 and "no point of the sweep has finished" in text
        assert (done.returncode == 0 or empty) and "damaged" not in text, (command, text)
        counts["reads"] += 1


def _workers(process):
    """The local workers of a sweep process (multiprocessing spawn children)."""
    found = []
    for child in psutil.Process(process.pid).children():
        try:
            if "spawn_main" in " ".join(child.cmdline()):
                found.append(child)
        except psutil.NoSuchProcess:
            pass
    return found


def _running_a_point(worker):
    """Whether a worker process has a point's temporary case file open."""
    try:
        return any(opened.path.endswith("point.h5") for opened in worker.open_files())
    except (psutil.NoSuchProcess, psutil.AccessDenied):
        return False


def _alive(processes):
    alive = []
    for process in processes:
        try:
            if process.status() != psutil.STATUS_ZOMBIE:
                alive.append(process)
        except psutil.NoSuchProcess:
            pass
    return alive


def leftovers(family, within=LEFTOVER_WAIT):
    """How many of the processes are still running after within s (then killed)."""
    deadline = time.monotonic() + within
    while _alive(family) and time.monotonic() < deadline:
        time.sleep(0.2)
    alive = _alive(family)
    for process in alive:
        process.kill()
    return len(alive)


class _Reading(threading.Thread):
    """read_state in a thread, so that a read while the sweep runs does not hold back
    the kill; join() raises what it raised."""

    def __init__(self, *args):
        super().__init__(daemon=True)
        self.args, self.error = args, None

    def run(self):
        try:
            read_state(*self.args)
        except BaseException as error:  # noqa: B036 (handed to join)
            self.error = error

    def join(self, timeout=None):
        super().join(timeout)
        if self.error is not None:
            raise self.error


def _wait_busy(process, workers, delay, out, folder, counts):
    """Wait delay s, reading the file meanwhile (mdo cases and mdo report while the
    sweep writes it), then until a worker runs a point; the busy workers, or None when
    the sweep ended first, and the read (a _Reading to join, or None)."""
    deadline = time.monotonic() + delay
    reading = None
    while process.poll() is None:
        if reading is None and out.exists():
            reading = _Reading(out, Path(folder) / "running", counts)
            reading.start()
        if time.monotonic() >= deadline:
            try:
                busy = [worker for worker in workers(process) if _running_a_point(worker)]
            except psutil.NoSuchProcess:  # the sweep ended meanwhile
                busy = []
            if busy:
                return busy, reading
        time.sleep(0.1)
    return None, reading


def _dead_folders(pids):
    return [folder for pid in pids
            for folder in glob.glob(os.path.join(tempfile.gettempdir(),
                                                 f"{POINT_FOLDERS}{pid}-*"))]


def killed_sweep(study, points, out, folder, schedule, rng):
    """Run the sweep into out, killing it as schedule says ([(kind, delay s)], kind
    "coordinator" or "worker"), resuming after each coordinator kill, until it ends;
    figures as a dict."""
    counts = {"coordinator": 0, "worker": 0, "resumes": 0, "reads": 0, "leftover": 0,
              "leaked": 0, "folders": 0}
    process, started = None, time.perf_counter()
    pending, victims = list(schedule), []  # pids of the killed workers
    while True:
        if process is None:
            resume = out.exists()
            counts["resumes"] += resume
            log = Path(folder) / f"run{counts['resumes']}.log"
            process = start(sweep_command(study, points, out, resume), log)
        if not pending:
            process.wait(RUN_TIMEOUT)
            assert process.returncode == 0, log.read_text()
            assert "leaked semaphore" not in log.read_text(), log.read_text()
            break
        kind, delay = pending[0]
        busy, reading = _wait_busy(process, _workers, delay, out, folder, counts)
        if busy is None:  # ended before the kill
            if reading is not None:
                reading.join()
            assert process.returncode == 0, log.read_text()
            break
        if kind == "worker":
            victim = busy[int(rng.integers(len(busy)))]
            try:
                victim.send_signal(signal.SIGKILL)
            except psutil.NoSuchProcess:  # ended meanwhile: try again
                continue
            finally:
                if reading is not None:
                    reading.join()
            pending.pop(0)
            counts["worker"] += 1
            victims.append(victim.pid)
            counts["leftover"] += leftovers([victim])
            continue  # the sweep goes on (a new worker takes over): read while it runs
        try:
            family = psutil.Process(process.pid).children(recursive=True)
            pids = [worker.pid for worker in _workers(process)]
        except psutil.NoSuchProcess:  # ended meanwhile
            continue
        process.send_signal(signal.SIGKILL)
        process.wait()
        if reading is not None:
            reading.join()
        pending.pop(0)
        counts["coordinator"] += 1
        victims.extend(pids)
        counts["leftover"] += leftovers(family)
        counts["leaked"] += "leaked semaphore" in log.read_text()
        read_state(out, folder, counts)
        process = None
    counts["wall"] = time.perf_counter() - started
    read_state(out, folder, counts)
    counts["folders"] = len(_dead_folders(victims))
    return counts


def point_figures(path):
    """{index: (status, objective, max_violation, inputs, design and objectives of its
    case)} of a sweep file, the numbers that must not depend on kills and resumes."""
    figures = {}
    with case_reader(path) as reader:
        cases = {case.name: case for case in reader.get_cases()}
    for row in read_points(path):
        case = cases.get(f"point {row['index']}")
        values = () if case is None else tuple(
            (name, np.asarray(value).tolist()) for name, value in
            sorted({**case.get_design_vars(), **case.get_objectives()}.items()))
        figures[row["index"]] = (row["status"], row["objective"], row["max_violation"],
                                 tuple(sorted(row["inputs"].items())), values)
    return figures


def differences(reference, other):
    """The indices of the points that differ (or are missing) between two point_figures."""
    return sorted(index for index in set(reference) | set(other)
                  if reference.get(index) != other.get(index))


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _dask_cluster(folder):
    """(scheduler address, scheduler process, worker processes) on loopback."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    scheduler = start([*dask, "--host", "127.0.0.1", "--port", str(port),
                       "--dashboard-address", ":0"], Path(folder) / "scheduler.log")
    workers = [start([sys.executable, "-m", "distributed.cli.dask_worker", address,
                      "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
                      "--dashboard-address", ":0"], Path(folder) / f"worker{n}.log")
               for n in range(2)]
    return address, scheduler, workers


def dask_sweep(study, points, out, folder, rng):
    """The sweep on a Dask cluster, one worker SIGKILLed while it runs a point; figures."""
    counts = {"dask_worker": 0, "reads": 0, "leftover": 0}
    address, scheduler, workers = _dask_cluster(folder)
    try:
        started = time.perf_counter()
        log = Path(folder) / "dask_sweep.log"
        process = start(sweep_command(study, points, out, scheduler=address), log)
        delay = float(rng.uniform(5.0, 15.0))
        busy, reading = _wait_busy(process, lambda _: [psutil.Process(w.pid) for w in workers
                                                       if w.poll() is None],
                                   delay, out, folder, counts)
        if busy is not None:
            victim = busy[int(rng.integers(len(busy)))]
            victim.send_signal(signal.SIGKILL)
            counts["dask_worker"] += 1
            counts["leftover"] += leftovers([victim])
        if reading is not None:
            reading.join()
        if busy is not None:
            read_state(out, folder, counts)
        process.wait(RUN_TIMEOUT)
        assert process.returncode == 0, log.read_text()
        counts["wall"] = time.perf_counter() - started
        read_state(out, folder, counts)
    finally:
        for member in [*workers, scheduler]:
            member.kill()
            member.wait()
    return counts


def soak(points=40, kills=6, seed=0, dask=True, folder=None, schedule=None):
    """Run the soak (see the module); the figures as a dict. schedule: the kills
    [(kind, delay s)] instead of drawing kills of them."""
    rng = np.random.default_rng(seed)
    with tempfile.TemporaryDirectory(prefix="soak-") as own:
        folder = Path(folder or own)
        study = reduced_study(folder)
        reference = folder / "reference.h5"
        started = time.perf_counter()
        run = start(sweep_command(study, points, reference), folder / "reference.log")
        run.wait(RUN_TIMEOUT)
        assert run.returncode == 0, (folder / "reference.log").read_text()
        figures = {"points": points, "reference_wall": time.perf_counter() - started}
        expected = point_figures(reference)
        if schedule is None:
            # kills spread over the reference's time, so that each lands in a running
            # sweep (a resume restarts the workers, a kill loses the points they ran)
            spacing = figures["reference_wall"] / (kills + 2)
            schedule = [(str(rng.choice(["coordinator", "worker"])),
                         float(rng.uniform(0.2, 0.8) * spacing)) for _ in range(kills)]
        figures["kills_planned"] = len(schedule)
        killed = folder / "killed.h5"
        figures["killed"] = killed_sweep(study, points, killed, folder, schedule, rng)
        figures["killed_differ"] = differences(expected, point_figures(killed))
        if dask:
            on_dask = folder / "dask.h5"
            figures["dask"] = dask_sweep(study, points, on_dask, folder, rng)
            figures["dask_differ"] = differences(expected, point_figures(on_dask))
        figures["complete"] = len(expected) == points
    return figures


def report(figures):
    """The figures as text."""
    killed = figures["killed"]
    lines = [f"sweep of {figures['points']} points (reduced default study, analysis mode) "
             f"on 2 workers; reference uninterrupted: {figures['reference_wall']:.1f} s",
             f"killed run: {killed['coordinator'] + killed['worker']} of "
             f"{figures['kills_planned']} planned kills landed in a running sweep: "
             f"{killed['coordinator']} coordinator kills, {killed['worker']} "
             f"worker kills, {killed['resumes']} resumes, {killed['reads']} intermediate "
             f"reads (mdo cases, mdo report: all exit 0, none damaged), "
             f"{killed['wall']:.1f} s",
             f"  leftover processes: {killed['leftover']}; 'leaked semaphore' warnings: "
             f"{killed['leaked']}; dead workers' point folders left: {killed['folders']}",
             f"  final file equals the reference point for point: "
             f"{'yes' if not figures['killed_differ'] else 'no ' + str(figures['killed_differ'])}"]
    if "dask" in figures:
        dask = figures["dask"]
        lines += [f"Dask (scheduler + 2 workers on loopback): {dask['dask_worker']} worker "
                  f"killed mid-point, 0 resumes, {dask['reads']} intermediate reads, "
                  f"leftover processes: {dask['leftover']}, {dask['wall']:.1f} s",
                  f"  final file equals the reference: "
                  f"{'yes' if not figures['dask_differ'] else 'no ' + str(figures['dask_differ'])}"]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m benchmarks.soak")
    parser.add_argument("--points", type=int, default=40)
    parser.add_argument("--kills", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args(argv)
    print(report(soak(args.points, args.kills, args.seed, dask=not args.no_dask)))


if __name__ == "__main__":
    main()
