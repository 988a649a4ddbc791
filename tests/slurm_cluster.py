"""A real one-node Slurm cluster for the tests (``../shared/SLURM.md``): Debian's ``slurm-wlm``
and ``munge``, installed with apt where they are missing, run as root with every file of their
own in one temporary folder: the munge key and socket, ``slurm.conf`` (which the clients and the
daemons find through ``SLURM_CONF``), the state, spool and log files. Outside it, one file for
the cluster's life: ``/etc/slurm/slurm.conf``, one ``Include`` line naming the temporary
``slurm.conf``, because the Snakemake plugin's job step drops ``SLURM_CONF`` from the
environment of the ``srun`` it starts inside each job, which then finds only the default
location. A machine that has its own ``/etc/slurm/slurm.conf`` is left alone (the test skips), as
is a munged it already runs (the cluster has its own socket and ports).

:func:`one_node_cluster` starts munged, slurmctld and slurmd in the foreground, waits until the
node is idle, yields a :class:`Cluster` and stops the three daemons by their process ids. Where
it cannot (not root, no apt, a daemon that does not come up) it skips the test, saying why.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

__all__ = ["Cluster", "SlurmJob", "one_node_cluster"]

PACKAGES = ("slurm-wlm", "munge")
EXECUTABLES = ("munged", "munge", "unmunge", "slurmctld", "slurmd", "sinfo", "sbatch", "squeue")
PARTITION = "main"
DEFAULT_CONF = Path("/etc/slurm/slurm.conf")
"""Where a Slurm client looks for its configuration without ``SLURM_CONF``."""
START_TIMEOUT_S = 60.0


@dataclass(frozen=True)
class SlurmJob:
    """One job as slurmctld holds it (``squeue --states=all``).

    Attributes:
        job_id: Slurm's job id.
        comment: the submitter's comment (the Snakemake plugin's ``rule_<rule>_wildcards_...``).
        state: e.g. ``COMPLETED``, ``RUNNING``, ``FAILED``.
        memory_mb: the job's memory request [MB].
        time_limit_min: its time limit [min] (None: unlimited).
        cpus: CPUs allocated or requested.
        nodes: the node list it ran on.
    """

    job_id: int
    comment: str
    state: str
    memory_mb: float
    time_limit_min: float | None
    cpus: int
    nodes: str

    @property
    def rule(self) -> str | None:
        """The Snakemake rule of a job the plugin submitted, else None."""
        found = re.fullmatch(r"rule_(.+?)(?:_wildcards_.*)?", self.comment)
        return found.group(1) if found else None


@dataclass(frozen=True)
class Cluster:
    """A running one-node cluster.

    Attributes:
        root: the temporary folder with its configuration, state and logs.
        conf: its ``slurm.conf``.
        node: the node's name (the host name).
        partition: the one partition, the default.
        cpus: the node's CPUs.
        memory_mb: the node's memory [MB], as slurmd measured it.
        env: ``os.environ`` with ``SLURM_CONF`` pointing at ``conf``, for every Slurm client.
    """

    root: Path
    conf: Path
    node: str
    partition: str
    cpus: int
    memory_mb: int
    env: dict[str, str]

    def run(self, *command: str, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
        """A Slurm client command against this cluster."""
        return subprocess.run(
            command, env=self.env, capture_output=True, text=True, timeout=timeout, check=False
        )

    def jobs(self) -> list[SlurmJob]:
        """Every job slurmctld still holds (finished ones for ``MinJobAge``, an hour here)."""
        fields = "%i|%T|%m|%l|%C|%N|%k"  # the comment last: it may hold any character
        listed = self.run("squeue", "--noheader", "--states=all", f"--format={fields}")
        assert listed.returncode == 0, listed.stderr
        jobs = []
        for line in listed.stdout.splitlines():
            job_id, state, memory, limit, cpus, nodes, comment = line.split("|", 6)
            memory_mb, limit_min = _megabytes(memory), _minutes(limit)
            jobs.append(
                SlurmJob(int(job_id), comment, state, memory_mb, limit_min, int(cpus), nodes)
            )
        return jobs

    def logs(self, characters: int = 3000) -> str:
        """The end of each daemon's log, for a failure message."""
        tails = []
        for log in sorted(self.root.glob("*.log")):
            tails.append(f"--- {log.name}\n{log.read_text(errors='replace')[-characters:]}")
        return "\n".join(tails)


def _megabytes(text: str) -> float:
    """A Slurm memory size (``1000M``, ``2G``, ``512K``) in MB."""
    factors = {"K": 1 / 1024, "M": 1.0, "G": 1024.0, "T": 1024.0**2}
    return float(text[:-1]) * factors[text[-1]] if text[-1] in factors else float(text)


def _minutes(text: str) -> float | None:
    """A Slurm time limit (``10:00``, ``1:00:00``, ``1-00:00:00``, ``UNLIMITED``) in minutes."""
    if text in ("UNLIMITED", "INFINITE", "NOT_SET"):
        return None
    days, _, clock = text.rpartition("-")
    parts = [int(p) for p in clock.split(":")]
    seconds = sum(value * 60**i for i, value in enumerate(reversed(parts)))
    return (int(days or 0) * 86400 + seconds) / 60.0


def _installed_or_skip() -> None:
    """Slurm and munge on PATH: installed with apt when missing, else the test is skipped."""
    if os.geteuid() != 0:
        pytest.skip("a one-node Slurm cluster needs root (its daemons run as root)")
    if all(shutil.which(name) for name in EXECUTABLES):
        return
    if shutil.which("apt-get") is None:
        pytest.skip(f"{' and '.join(PACKAGES)} are missing and there is no apt-get")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    install = ["apt-get", "install", "-y", "--no-install-recommends", *PACKAGES]
    for command in (["apt-get", "update"], install):
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            pytest.skip(f"`{' '.join(command)}` failed: {done.stderr.strip()[-300:]}")
    missing = [name for name in EXECUTABLES if shutil.which(name) is None]
    if missing:
        pytest.skip(f"apt-get installed {' '.join(PACKAGES)}, but {missing} are not on PATH")


def _free_ports(count: int) -> list[int]:
    """``count`` TCP ports that are free now on the loopback interface."""
    sockets = [socket.socket() for _ in range(count)]
    try:
        for s in sockets:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in sockets]
    finally:
        for s in sockets:
            s.close()


def _node_hardware(node: str) -> tuple[int, int, str]:
    """CPUs, memory [MB] and the ``NodeName=`` line of this machine as slurmd sees it."""
    found = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, timeout=60)
    lines = found.stdout.splitlines()
    line = next((text for text in lines if text.startswith("NodeName=")), "")
    values = dict(item.split("=", 1) for item in line.split())
    if "CPUs" not in values or "RealMemory" not in values:
        pytest.skip(f"`slurmd -C` did not describe the node: {found.stdout} {found.stderr}")
    values["NodeName"] = node
    return (
        int(values["CPUs"]),
        int(values["RealMemory"]),
        " ".join(f"{k}={v}" for k, v in values.items()),
    )


def _slurm_conf(root: Path, node: str, node_line: str, munge_socket: Path) -> str:
    """The cluster's ``slurm.conf`` (SLURM.md's set-up, every file under ``root``)."""
    ctld_port, slurmd_port = _free_ports(2)
    return "\n".join(
        [
            "ClusterName=prosiptest",
            f"SlurmctldHost={node}(127.0.0.1)",
            f"SlurmctldPort={ctld_port}",
            f"SlurmdPort={slurmd_port}",
            "SlurmUser=root",
            "SlurmdUser=root",
            "AuthType=auth/munge",
            "CredType=cred/munge",
            f"AuthInfo=socket={munge_socket}",
            f"StateSaveLocation={root / 'state'}",
            f"SlurmdSpoolDir={root / 'spool'}",
            f"SlurmctldPidFile={root / 'slurmctld.pid'}",
            f"SlurmdPidFile={root / 'slurmd.pid'}",
            f"SlurmctldLogFile={root / 'slurmctld.log'}",
            f"SlurmdLogFile={root / 'slurmd.log'}",
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "MpiDefault=none",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core_Memory",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            "JobCompType=jobcomp/none",
            "MailProg=/bin/true",
            "ReturnToService=2",
            "MinJobAge=3600",  # finished jobs stay visible to squeue for the whole test
            f"{node_line} NodeAddr=127.0.0.1 State=UNKNOWN",
            f"PartitionName={PARTITION} Nodes={node} Default=YES MaxTime=INFINITE State=UP",
            "",
        ]
    )


class _Daemon:
    """A daemon started in the foreground, its output in ``<root>/<name>.out``."""

    def __init__(self, name: str, command: list[str], root: Path, env: dict[str, str]) -> None:
        self.name = name
        with (root / f"{name}.out").open("w") as out:
            self.process = subprocess.Popen(
                command, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True
            )

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self) -> None:
        """SIGTERM to its process id, SIGKILL if it has not ended after 20 s."""
        if not self.alive():
            return
        os.kill(self.process.pid, signal.SIGTERM)
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.kill(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=20)


def _wait(what: str, check: Callable[[], bool], daemons: list[_Daemon], root: Path) -> None:
    """Wait until ``check()`` holds; skip (with the logs) if a daemon ends or time runs out."""
    deadline = time.monotonic() + START_TIMEOUT_S
    while True:
        dead = [d.name for d in daemons if not d.alive()]
        if not dead and check():
            return
        if dead or time.monotonic() > deadline:
            reason = f"{', '.join(dead)} stopped" if dead else f"no {what} in {START_TIMEOUT_S} s"
            logs = "\n".join(
                f"{p.name}: {p.read_text(errors='replace')[-600:]}"
                for p in sorted(root.glob("*.out")) + sorted(root.glob("*.log"))
            )
            pytest.skip(f"the one-node Slurm cluster did not come up ({reason}):\n{logs}")
        time.sleep(0.5)


def _succeeds(command: str, env: dict[str, str]) -> bool:
    done = subprocess.run(command, shell=True, env=env, capture_output=True, timeout=30)
    return done.returncode == 0


@contextlib.contextmanager
def one_node_cluster() -> Iterator[Cluster]:
    """Start a one-node cluster, yield it, stop its daemons (skips the test where it cannot)."""
    _installed_or_skip()
    if DEFAULT_CONF.exists():
        pytest.skip(f"this machine has its own {DEFAULT_CONF}; the test leaves its Slurm alone")
    root = Path(tempfile.mkdtemp(prefix="prosip-slurm-"))  # short: munge's socket path
    daemons: list[_Daemon] = []
    try:
        for folder in ("state", "spool", "munge"):
            (root / folder).mkdir(mode=0o700)
        key = root / "munge/munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        munge_socket = root / "munge/munge.socket"
        node = socket.gethostname().split(".")[0]
        cpus, memory_mb, node_line = _node_hardware(node)
        conf = root / "slurm.conf"
        conf.write_text(_slurm_conf(root, node, node_line, munge_socket))
        DEFAULT_CONF.parent.mkdir(parents=True, exist_ok=True)
        DEFAULT_CONF.write_text(f"Include {conf}\n")
        env = {**os.environ, "SLURM_CONF": str(conf)}

        munged = ["munged", "--foreground", "--force", f"--key-file={key}"]
        munged += [f"--socket={munge_socket}", f"--pid-file={root / 'munge/munged.pid'}"]
        munged += [f"--log-file={root / 'munged.log'}", f"--seed-file={root / 'munge/seed'}"]
        daemons.append(_Daemon("munged", munged, root, env))
        credential = f"munge --socket={munge_socket} -n | unmunge --socket={munge_socket}"
        _wait("munge credential", lambda: _succeeds(credential, env), daemons, root)

        daemons.append(_Daemon("slurmctld", ["slurmctld", "-D", "-i", "-f", str(conf)], root, env))
        _wait("slurmctld", lambda: _succeeds("scontrol ping | grep -q UP", env), daemons, root)
        daemons.append(_Daemon("slurmd", ["slurmd", "-D", "-N", node, "-f", str(conf)], root, env))
        idle = f"sinfo --noheader --nodes={node} --format=%T | grep -qx idle"
        _wait("idle node", lambda: _succeeds(idle, env), daemons, root)
        yield Cluster(root, conf, node, PARTITION, cpus, memory_mb, env)
    finally:
        if daemons and daemons[-1].name == "slurmd" and daemons[-1].alive():
            subprocess.run(["scancel", "--full", "--user", "root"], env=env, timeout=30)
        for daemon in reversed(daemons):
            daemon.stop()
        DEFAULT_CONF.unlink(missing_ok=True)
        shutil.rmtree(root, ignore_errors=True)
