"""`predstop sweep --scheduler`: the same sweep on a real Dask LocalCluster (scheduler and worker
processes on loopback) writes the same CSV bytes as the local pool with --jobs 2; a worker killed
mid-sweep loses and duplicates no run; without dask the option is one line naming the extra."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed", reason="the distributed extra (pip install predstop[distributed])")

from predstop.sweep import iter_sweep, parse_vary  # noqa: E402
from predstop.output import rows_csv_writer  # noqa: E402
from predstop.scenario import load_scenario  # noqa: E402

EXE = str(Path(sys.executable).with_name("predstop"))
SWEEP = ["sweep", "--runs", "24", "--controllers", "predictive,reactive", "--vary", "plant.inertia_kgm2=4.5e-4:5.5e-4"]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as c:
        yield c


def cli(*args, check=True):
    proc = subprocess.run([EXE, *args], capture_output=True, text=True, check=False)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def local_csv(tmp_path_factory):
    path = tmp_path_factory.mktemp("local") / "local.csv"
    cli(*SWEEP, "--jobs", "2", "--csv", str(path))
    return path.read_bytes()


def test_cluster_sweep_is_byte_identical_to_the_local_pool(cluster, local_csv, tmp_path):
    out = tmp_path / "dask.csv"
    proc = cli(*SWEEP, "--scheduler", cluster.scheduler_address, "--csv", str(out), "--json")
    assert out.read_bytes() == local_csv
    assert '"runs": 24' in proc.stdout


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_run(cluster, local_csv, tmp_path):
    scenario = load_scenario("paper")
    ranges = parse_vary(["plant.inertia_kgm2=4.5e-4:5.5e-4"])
    client = distributed.Client(cluster.scheduler_address, set_as_default=False)
    try:
        pids = client.run(os.getpid)
        batches = iter_sweep(scenario, 24, 1, ranges, ("predictive", "reactive"), None,
                                   scheduler=cluster.scheduler_address)
        out = tmp_path / "killed.csv"
        killed = None
        with rows_csv_writer(out) as write:
            for rows in batches:
                write(rows)
                if killed is None:  # kill a worker that holds sweep tasks (running or queued)
                    processing = client.processing()
                    victim = max(processing, key=lambda w: len(processing[w]))
                    lost = [k for k in processing[victim] if str(k).startswith("predstop-sweep-")]
                    killed = pids[victim]
                    os.kill(killed, signal.SIGKILL)
        assert killed is not None and lost, "the killed worker held no sweep task"
        client.wait_for_workers(2, timeout=60)
        assert killed not in client.run(os.getpid).values()  # the nanny started a new worker
    finally:
        client.close()
    assert out.read_bytes() == local_csv


def test_without_dask_scheduler_is_one_line_naming_the_extra(tmp_path):
    blocker = tmp_path / "block"
    blocker.mkdir()
    # A meta path finder that hides dask, as on an install without the extra.
    (blocker / "sitecustomize.py").write_text(
        "import sys\n"
        "class _Hide:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name in ('dask', 'distributed') or name.startswith(('dask.', 'distributed.')):\n"
        "            raise ImportError(name)\n"
        "sys.meta_path.insert(0, _Hide())\n")
    env = dict(os.environ, PYTHONPATH=str(blocker))
    proc = subprocess.run([EXE, "sweep", "--runs", "2", "--scheduler", "tcp://127.0.0.1:1"], capture_output=True,
                          text=True, env=env, check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "pip install predstop[distributed]" in lines[0], proc.stderr


def test_unreachable_scheduler_is_one_line(tmp_path, monkeypatch):
    from predstop import distributed as dist

    monkeypatch.setattr(dist, "CONNECT_TIMEOUT_S", 1.0)
    with pytest.raises(dist.DistributedError, match="cannot connect"):
        dist.connect("tcp://127.0.0.1:9")


def test_an_invalid_drawn_case_is_named_before_any_work(cluster):
    from predstop.errors import SweepCaseError

    scenario = load_scenario("paper")
    with pytest.raises(SweepCaseError, match="run 0: motion.target_deg"):
        iter_sweep(scenario, 5, 1, {"motion.target_deg": (-20.0, -10.0)}, ("predictive",),
                         scheduler=cluster.scheduler_address)
