"""examples/sweeps/: the Slurm job array on a real one-node Slurm cluster (munged, slurmctld and
slurmd started here as root), one task killed mid-run and requeued, merged into exactly the
unsharded sweep; the Kubernetes Indexed Job against the batch/v1 Job schema, running the same
sweep as the Slurm script."""

import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import kubernetes_validate
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
ESC = ROOT / "target" / "release" / "esc"
SCRIPT = ROOT / "examples" / "sweeps" / "slurm-array.sh"
JOB = ROOT / "examples" / "sweeps" / "kubernetes-indexed-job.yaml"
# Small enough for 2 cores, long enough (a few seconds a task) to kill a task mid-run.
SHARDS, SEEDS, T_END = 4, 800, 10


def esc():
    if not ESC.is_file():
        subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "esc-cli"], cwd=ROOT, check=True)
    return ESC


def fake_esc(directory):
    """The environment less ESC*, with an `esc` on the PATH that prints its arguments, one a
    line, instead of sweeping."""
    directory.mkdir(exist_ok=True)
    path = directory / "esc"
    path.write_text('#!/bin/sh\nprintf "%s\\n" "$@"\n')
    path.chmod(0o755)
    env = {k: v for k, v in os.environ.items() if not k.startswith("ESC")}
    return {**env, "PATH": f"{directory}:{env['PATH']}"}


def script_args(env, task):
    """The esc arguments slurm-array.sh runs as array task `task` with its own --cpus-per-task,
    read by running the script with the fake esc of `env` on the PATH."""
    env = {**env, "SLURM_ARRAY_TASK_ID": str(task), "SLURM_CPUS_PER_TASK": sbatch_option("cpus-per-task")}
    out = subprocess.run(["bash", str(SCRIPT)], env=env, capture_output=True, text=True, check=True).stdout
    return out.splitlines()


def sbatch_option(name):
    return re.search(rf"^#SBATCH --{name}=(\S+)$", SCRIPT.read_text(), re.M).group(1)


def option(args, flag):
    return args[args.index(flag) + 1]


def without(args, *flags):
    """`args` less each flag in `flags` and its value."""
    kept, skip = [], False
    for arg in args:
        if skip:
            skip = False
        elif arg in flags:
            skip = True
        else:
            kept.append(arg)
    return kept


# --- Kubernetes -------------------------------------------------------------------------------


def test_kubernetes_job_passes_the_job_schema_and_runs_the_slurm_sweep(tmp_path):
    job = yaml.safe_load(JOB.read_text())
    version = kubernetes_validate.latest_version()
    kubernetes_validate.validate(job, version, strict=True)
    # The checker rejects what the API server would: an unknown field, a mistyped quantity.
    for broken in ({**job, "spec": {**job["spec"], "completionsMode": "Indexed"}},
                   {**job, "spec": {**job["spec"], "completions": "16"}}):
        with pytest.raises(kubernetes_validate.ValidationError):
            kubernetes_validate.validate(broken, version, strict=True)

    spec = job["spec"]
    container, = spec["template"]["spec"]["containers"]
    mounts = [m["mountPath"] for m in container["volumeMounts"]]
    env = fake_esc(tmp_path / "bin")
    shards = int(sbatch_option("array").split("-")[1])
    assert spec["completionMode"] == "Indexed" and spec["completions"] == shards
    for index in range(spec["completions"]):
        pod = subprocess.run([*container["command"], *container["args"]], capture_output=True, text=True,
                             env={**env, "JOB_COMPLETION_INDEX": str(index)}, check=True).stdout.splitlines()
        slurm = script_args(env, index + 1)
        assert pod[0] == slurm[0] == "sweep"
        assert option(slurm, "--shard") == f"{index + 1}/{shards}"
        # The same sweep, each on the CPUs it asks for, into the same tree on the shared volume.
        assert without(pod, "--threads", "--out") == without(slurm, "--threads", "--out")
        assert option(pod, "--threads") == container["resources"]["requests"]["cpu"]
        assert option(slurm, "--threads") == sbatch_option("cpus-per-task")
        out = option(pod, "--out")
        assert any(out.startswith(m.rstrip("/") + "/") for m in mounts), (out, mounts)
        assert out.lstrip("/") == option(slurm, "--out")


# --- Slurm ------------------------------------------------------------------------------------


def run(*cmd, env, check=True):
    return subprocess.run(cmd, env=env, capture_output=True, text=True, check=check).stdout


def install_slurm():
    if all(shutil.which(p) for p in ("munged", "slurmctld", "slurmd", "sbatch")):
        return
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    install = ["apt-get", "install", "-y", "--no-install-recommends", "slurm-wlm", "munge"]
    if subprocess.run(install, env=env, capture_output=True).returncode != 0:
        subprocess.run(["apt-get", "update", "-qq"], env=env, check=True)
        subprocess.run(install, env=env, check=True, capture_output=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def slurm_conf(d):
    host = socket.gethostname().split(".")[0]
    return f"""ClusterName=esctest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire also delays a requeued job's start (default 120 s).
AuthInfo=socket={d}/munge.socket,cred_expire=5
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
# Containers seldom have cgroups: track processes by parentage, bind no tasks.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
NodeName={host} NodeAddr=127.0.0.1 CPUs={len(os.sched_getaffinity(0))} State=UNKNOWN
PartitionName=esc Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


@pytest.fixture
def slurm():
    """A one-node Slurm cluster of this machine, all its state in one temporary directory;
    yields the environment that points the Slurm commands at it."""
    if os.geteuid() != 0:
        pytest.skip("a Slurm cluster needs root: slurmd runs the jobs as root and apt-get installs it")
    install_slurm()
    # munged wants every directory above its socket searchable by all (pytest's tmp is 0700).
    d = Path(tempfile.mkdtemp(prefix="esc-slurm-"))
    d.chmod(0o755)
    (d / "state").mkdir()
    (d / "spool").mkdir()
    (d / "munge.key").write_bytes(os.urandom(1024))
    (d / "munge.key").chmod(0o400)
    (d / "slurm.conf").write_text(slurm_conf(d))
    env = {**os.environ, "SLURM_CONF": str(d / "slurm.conf")}
    daemons = []
    try:
        daemons.append(subprocess.Popen(
            ["munged", "-F", f"--key-file={d}/munge.key", f"--socket={d}/munge.socket",
             f"--pid-file={d}/munged.pid", f"--log-file={d}/munged.log", f"--seed-file={d}/munged.seed"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        wait_for(lambda: (d / "munge.socket").exists() or daemons[0].poll() is not None, 20)
        for daemon in ("slurmctld", "slurmd"):
            daemons.append(subprocess.Popen([daemon, "-D"], env=env,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        up = wait_for(lambda: any(p.poll() is not None for p in daemons)
                      or run("sinfo", "-h", "-N", "-o", "%T", env=env, check=False).strip() == "idle", 60)
        if not up or any(p.poll() is not None for p in daemons):
            logs = " | ".join(f"{n}: {tail(d / n)}" for n in ("munged.log", "slurmctld.log", "slurmd.log"))
            pytest.skip(f"the Slurm daemons did not bring the node up in this container: {logs}")
        yield env
    finally:
        if daemons:
            subprocess.run(["scancel", "--full", "--user=root"], env=env, capture_output=True)
            wait_for(lambda: not run("squeue", "-h", env=env, check=False).strip(), 30)
        for p in reversed(daemons):
            p.terminate()
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        shutil.rmtree(d, ignore_errors=True)


def wait_for(ready, seconds, every=0.1):
    """The first true value of `ready()` within `seconds`, else None."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if value := ready():
            return value
        time.sleep(every)
    return None


def tail(path, lines=3):
    return " / ".join(path.read_text(errors="replace").splitlines()[-lines:]) if path.exists() else "no log"


def states(job, env):
    """Array task id → state, finished tasks included (slurmctld keeps them MinJobAge, 300 s)."""
    out = run("squeue", "-h", "-r", "-t", "all", "-j", job, "-o", "%K %T", env=env)
    return {int(k): s for k, s in (line.split() for line in out.splitlines())}


def rows(part):
    """Complete data rows of a part file (a row being written has no newline yet)."""
    text = part.read_text() if part.exists() else ""
    return max(text.count("\n") - 1, 0)


def test_slurm_array_with_a_requeued_task_merges_into_the_unsharded_sweep(slurm, tmp_path):
    env = {**slurm, "ESC": str(esc()), "ESC_SWEEP_SHARDS": str(SHARDS), "ESC_SWEEP_SEEDS": str(SEEDS),
           "ESC_SWEEP_T_END": str(T_END), "ESC_SWEEP_OUT": str(tmp_path / "sweep")}
    (tmp_path / "sweep").mkdir()
    job = run("sbatch", "--parsable", f"--array=1-{SHARDS}", "--cpus-per-task=1",
              f"--output={tmp_path}/sweep/slurm-%A_%a.out", str(SCRIPT), env=env).strip().split(";")[0]
    per_shard = SEEDS // SHARDS
    part = {k: tmp_path / "sweep" / f"shard-{k}" / f"sweep.part-{k}-of-{SHARDS}.csv" for k in range(1, SHARDS + 1)}

    # Kill the first task that is running and has written rows.
    victims = wait_for(lambda: [k for k, s in states(job, env).items() if s == "RUNNING" and rows(part[k])], 120)
    assert victims, states(job, env)
    k = victims[0]
    task = f"{job}_{k}"
    run("scancel", task, env=env)
    assert wait_for(lambda: states(job, env)[k] == "CANCELLED", 60), states(job, env)
    done_before = rows(part[k])
    assert 0 < done_before < per_shard, "the task was not killed mid-run"
    # Slurm 22.05 requeues a cancelled batch job (an array task too): it runs again.
    run("scontrol", "requeue", task, env=env)

    assert wait_for(lambda: all(s == "COMPLETED" for s in states(job, env).values()), 150, every=0.5), \
        states(job, env)
    assert "Restarts=1" in run("scontrol", "show", "job", task, env=env)
    log = (tmp_path / "sweep" / f"slurm-{job}_{k}.out").read_text()
    assert f"{done_before} already done, {per_shard - done_before} run" in log, log

    merged, full = tmp_path / "merged", tmp_path / "full"
    run(env["ESC"], "sweep", "merge", *(str(p.parent) for p in part.values()), "--out", str(merged), env=env)
    # The unsharded sweep with the arguments the script ran, read from the script itself.
    scaled = {name: value for name, value in env.items() if name.startswith("ESC_SWEEP_")}
    args = without(script_args(fake_esc(tmp_path / "bin") | scaled, 1), "--shard", "--out", "--threads")
    assert args[:1] == ["sweep"] and option(args, "--seeds") == str(SEEDS)
    run(env["ESC"], *args, "--out", str(full), env=env)

    lines = (merged / "sweep.csv").read_text().splitlines()
    assert [int(line.split(",")[0]) for line in lines[1:]] == list(range(SEEDS))
    names = sorted(p.name for p in full.iterdir())
    assert "sweep.csv" in names and sorted(p.name for p in merged.iterdir()) == names
    for name in names:
        assert (merged / name).read_bytes() == (full / name).read_bytes(), name
