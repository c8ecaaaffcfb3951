"""Corpus benchmark (issue 13): ``motionscope.batch`` and ``match --all`` on Dask.

* **batch**: the 174 ``bvh/bandai-1`` takes, the 188 ``asf_amc/hdm05`` clips, and both with the
  112 ``bvh/bandai-2`` takes (three times the work), with 1 and 2 workers, against a plain loop
  over the Python API in one process (goals: 2 workers at least 1.7x faster than 1; 1 worker
  within 1.2x of the plain loop), over ``--runs`` rounds; beside them, in the same rounds, the
  batches without their head start (``SERIAL_BATCH``), what Dask alone costs (``DASK_ALONE``) and
  so the best a batch whose takes wait for Dask to start could do. Each run is a new process, as a
  user runs it: the plain loop a script doing what each worker does per take
  (``motionscope.corpus.take.analyse_take``: hash, read, keyframes, symmetry whole and per
  segment), the batches ``motionscope batch`` (starting and closing the ``LocalCluster``,
  writing the three Parquet files). A loop in this process times each stage alone: where a
  take's time goes.
* **memory**: a worker's peak RSS after batches of 50, 100 and 174 Bandai-1 takes, each on a
  new one-worker cluster (goal: flat as the corpus grows).
* **match**: ``match --all`` over the first ``--match-takes`` HDM05 clips (every pair once),
  with each of ``--match-workers``; with every clip, the precision at 1 across actors that its
  matrix gives (each clip's nearest among the other actors' clips).
* **estimate**: a 10,000-take archive on a 16-worker cluster, from the measured per-take costs.

    python benchmarks/bench_corpus.py [--parts batch memory match] [--runs 5] [--match-takes N]
        [--match-workers 1 2] [--write-results]

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from bench_compare import DATA, HDM05_NAME
from bench_load import machine
from results import commit, markdown_table, write_subsections
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.corpus.identity import identify
from motionscope.corpus.match import match_all
from motionscope.corpus.tables import write_tables

SECTION = "# Corpus benchmark"
COLLECTIONS = {
    "bandai-1": (("bvh/bandai-1", "*.bvh"),),
    "hdm05": (("asf_amc/hdm05", "*.amc"),),
    "all three": (("bvh/bandai-1", "*.bvh"), ("bvh/bandai-2", "*.bvh"), ("asf_amc/hdm05", "*.amc")),
}
"""The collections the batch part runs: name -> its (folder, pattern)s. The third, Bandai-1,
Bandai-2 and HDM05 together, is three times the work of either alone: how the engine does once
its fixed cost is spread over more takes."""
MEMORY_SIZES = (50, 100, 174)
ARCHIVE, CLUSTER = 10_000, 16


def takes_of(collection: str) -> list[Path]:
    return sorted(path for folder, pattern in COLLECTIONS[collection] for path in (DATA / folder).glob(pattern))


def stage_seconds(takes: list[Path]) -> dict[str, float]:
    """Seconds over ``takes`` of each stage of ``analyse_take``, one after the other as it runs them."""
    from motionscope.features.symmetry import symmetry_summary
    from motionscope.keyframes import extract_keyframes

    seconds: dict[str, float] = defaultdict(float)
    for path in takes:
        started = time.perf_counter()
        identify(path, {})
        hashed = time.perf_counter()
        motion = motionscope.load(path)
        read = time.perf_counter()
        keys = extract_keyframes(motion, "robust")
        found = time.perf_counter()
        symmetry_summary(motion, segments=keys.segments())
        done = time.perf_counter()
        seconds["hash"] += hashed - started
        seconds["read"] += read - hashed
        seconds["keyframes"] += found - read
        seconds["symmetry"] += done - found
    return seconds


LOOP = (
    "import sys\n"
    "from motionscope.corpus.take import analyse_take\n"
    "for path in sys.argv[1:]:\n"
    "    analyse_take(path, 'robust', {})\n"
)
"""The plain loop, as a script would run it: what each worker does per take."""
BATCH = "from motionscope.cli import main; main()"
SERIAL_BATCH = "import motionscope.corpus.engine as engine\nengine.may_head_start = lambda: False\n" + BATCH
"""``motionscope batch`` without its head start (``motionscope.corpus.head``): every take waits
for Dask's import and the cluster's start, as before the head start."""
ENDS_AS_THE_CLI = "import atexit, os; atexit.register(os._exit, 0)\n"
"""The start of a process that ends as ``motionscope`` ends: once the exit handlers registered
after it have run, without the interpreter's teardown (``cli.Ending``)."""
DASK_ALONE = ENDS_AS_THE_CLI + (
    "import sys\n"
    "import dask, distributed\n"
    "from motionscope.corpus.engine import LOCAL_CLUSTER, LOCAL_WORKERS\n"
    "with dask.config.set(LOCAL_WORKERS), distributed.LocalCluster(n_workers=int(sys.argv[1]), **LOCAL_CLUSTER) as cluster, \\\n"
    "        distributed.Client(cluster) as client:\n"
    "    client.submit(sum, [1, 2]).result()\n"
)
"""What Dask alone costs, with none of motionscope's analysis: its import, a ``LocalCluster`` of
N workers started as a batch starts it (``engine.LOCAL_WORKERS``, ``engine.LOCAL_CLUSTER``), one
task, the cluster closed, the process ended as a batch ends. Less ``NUMPY_ALONE`` (which the plain
loop pays too), a floor under what a batch pays beyond the plain loop, to within the interpreter's
teardown of the analysis's modules, which the loop pays and a batch leaves out (0.03-0.04 s)."""
NUMPY_ALONE = ENDS_AS_THE_CLI + "import numpy\n"
"""Python started, numpy imported, the process ended as ``DASK_ALONE`` ends: the part of it a
plain loop pays too."""


def process_seconds(code: str, arguments: list[str]) -> float:
    """Wall seconds of ``python -c code arguments...`` as a new process, from its start to its end."""
    return processes_seconds(code, [arguments])


def processes_seconds(code: str, argument_lists: list[list[str]]) -> float:
    """Wall seconds of one new ``python -c code arguments...`` process per argument list, all
    started together, from their start to the end of the last."""
    started = time.perf_counter()
    running = [subprocess.Popen([sys.executable, "-c", code, *arguments], stdout=subprocess.DEVNULL) for arguments in argument_lists]
    if any(process.wait() != 0 for process in running):
        raise SystemExit(f"a process of {code!r} failed")
    return time.perf_counter() - started


@dataclass(frozen=True)
class Round:
    """Wall seconds of one round of the batch part on a collection, each a new process: the plain
    loop, the 1-worker and the 2-worker batch; the plain loop and the 1-worker batch of the
    collection's smallest take alone (their fixed costs: imports, for the batch also the cluster's
    start and close and the writing); Dask alone with 1 and 2 workers (``DASK_ALONE``),
    Python with numpy alone (``NUMPY_ALONE``), and two plain loops side by side, each over every
    other take (``pair``: what 2 cores give 2 processes with no engine at all)."""

    loop: float
    one: float
    two: float
    one_serial: float
    two_serial: float
    loop_fixed: float
    fixed: float
    dask_one: float
    dask_two: float
    numpy: float
    pair: float

    @property
    def best_overhead(self) -> float:
        """The least a 1-worker batch whose takes wait for Dask to start can take over the loop:
        the loop's work and imports, plus what Dask alone costs beyond Python and numpy."""
        return (self.loop + self.dask_one - self.numpy) / self.loop

    @property
    def pair_gain(self) -> float:
        """What two processes gain over one on this machine with no engine: the loop over the pair."""
        return self.loop / self.pair

    @property
    def work_pace(self) -> float:
        """What two processes gain over one on this machine once started: the loop's work after
        its start (``loop - loop_fixed``) over the pair's, each of the two having paid that start
        (Python, numpy and the analysis imported) at the same time."""
        return (self.loop - self.loop_fixed) / (self.pair - self.loop_fixed)

    @property
    def serial_best_gain(self) -> float:
        """The most 2 workers whose takes wait for Dask to start could gain over the 1-worker
        batch beside them (both without their head start): the 2-worker batch pays at least
        Dask alone beyond Python and numpy, and what two plain loops side by side take (each
        importing the analysis and doing half the takes)."""
        return self.one_serial / (self.dask_two - self.numpy + self.pair)

    @property
    def best_gain(self) -> float:
        """The most 2 workers with a head start could gain over the 1-worker batch beside them.
        The 2-worker batch starts as the plain loop over the smallest take does (Python, numpy,
        the analysis), then pays Dask alone beyond Python and numpy, in which the other core
        can analyse takes (the head start) but no worker has begun; the rest of the loop's work
        goes at best as fast as two plain loops side by side do theirs once started
        (``work_pace``)."""
        dask = self.dask_two - self.numpy
        rest = self.loop - self.loop_fixed - dask
        return self.one / (self.loop_fixed + dask + rest / self.work_pace)


def batch_round(collection: str, takes: list[str], folder: Path) -> Round:
    """One round of the batch part on a collection. Each batch writes into a new folder: given its
    former output, a batch would reuse the rows of the takes it finds unchanged there and analyse none."""
    loop = process_seconds(LOOP, takes)
    fresh = Path(tempfile.mkdtemp(dir=folder))
    smallest = min(takes, key=lambda take: Path(take).stat().st_size)

    def batch_seconds(inputs: list[str], workers: int, name: str, code: str = BATCH) -> float:
        return process_seconds(code, ["batch", *inputs, "-o", str(fresh / f"{name}.parquet"), "--workers", str(workers), "--quiet"])

    one, two = (batch_seconds(takes, workers, f"{collection}-{workers}") for workers in (1, 2))
    one_serial, two_serial = (batch_seconds(takes, workers, f"{collection}-{workers}-serial", SERIAL_BATCH) for workers in (1, 2))
    fixed = batch_seconds([smallest], 1, f"{collection}-fixed")
    dask_one, dask_two = (process_seconds(DASK_ALONE, [str(workers)]) for workers in (1, 2))
    pair = processes_seconds(LOOP, [takes[0::2], takes[1::2]])
    return Round(loop, one, two, one_serial, two_serial, process_seconds(LOOP, [smallest]), fixed, dask_one, dask_two,
                 process_seconds(NUMPY_ALONE, []), pair)


def batch_part(folder: Path, runs: int) -> tuple[list[str], dict]:
    """The batch table per collection, and the figures the estimate needs, over ``runs`` rounds
    (after one warm-up run of the plain loop: the files in the page cache, the bytecode written).
    Every run is a new process, as a user runs them: the plain loop a script over the Python API,
    the batches ``motionscope batch``; each pays for its own imports and its workers. In each round
    the three take turns, so that the ratios are of runs side by side."""
    rows, serial_rows, floors, costs = [], [], [], {}
    for collection in COLLECTIONS:
        takes = [str(path) for path in takes_of(collection)]
        process_seconds(LOOP, takes)
        rounds = [batch_round(collection, takes, folder) for _ in range(runs)]
        loop, one, two, one_serial, two_serial, loop_fixed, fixed, dask_one, dask_two, numpy, pair = (
            Spread.of(getattr(each, name) for each in rounds)
            for name in ("loop", "one", "two", "one_serial", "two_serial", "loop_fixed", "fixed", "dask_one", "dask_two", "numpy",
                         "pair"))  # fmt: skip
        pair_gain = Spread.of(each.pair_gain for each in rounds)
        work_pace = Spread.of(each.work_pace for each in rounds)
        overhead = Spread.of(each.one / each.loop for each in rounds)
        gain = Spread.of(each.one / each.two for each in rounds)
        serial_overhead = Spread.of(each.one_serial / each.loop for each in rounds)
        serial_gain = Spread.of(each.one_serial / each.two_serial for each in rounds)
        saved_one = Spread.of(each.one_serial - each.one for each in rounds)
        saved_two = Spread.of(each.two_serial - each.two for each in rounds)
        best_overhead = Spread.of(each.best_overhead for each in rounds)
        best_gain = Spread.of(each.best_gain for each in rounds)
        serial_best_gain = Spread.of(each.serial_best_gain for each in rounds)
        corpus = motionscope.batch(takes, None, workers=2)
        writing = spread_time(lambda _: write_tables(folder / f"{collection}-w.parquet", corpus.takes, corpus.segments, corpus.errors),  # noqa: B023
                              runs)  # fmt: skip
        per_round = [stage_seconds([Path(take) for take in takes]) for _ in range(runs)]
        stages = {stage: Spread.of(seconds[stage] for seconds in per_round) for stage in per_round[0]}
        rows.append([
            f"{collection} ({len(takes)} takes, {corpus.errors.num_rows} failed)", f"{loop:.1f}", f"{one:.1f}", f"{two:.1f}",
            f"{overhead:.2f}x (goal at most 1.2x: {goal(overhead, 1.2)})",
            f"{gain:.2f}x (goal at least 1.7x: {goal(gain, 1.7, at_most=False)})", f"{fixed:.2f}",
        ])  # fmt: skip
        serial_rows.append([collection, f"{one_serial:.1f}", f"{two_serial:.1f}", f"{serial_overhead:.2f}x", f"{serial_gain:.2f}x",
                            f"{saved_one:.2f}", f"{saved_two:.2f}"])  # fmt: skip
        floors.append([collection, f"{loop_fixed:.2f}", f"{numpy:.2f}", f"{dask_one:.2f}", f"{dask_two:.2f}",
                       f"{pair:.1f} ({pair_gain:.2f}x; once started {work_pace:.2f}x)",
                       f"{best_overhead:.2f}x (goal at most 1.2x: {goal(best_overhead, 1.2)})",
                       f"{serial_best_gain:.2f}x (goal at least 1.7x: {goal(serial_best_gain, 1.7, at_most=False)})",
                       f"{best_gain:.2f}x (goal at least 1.7x: {goal(best_gain, 1.7, at_most=False)})"])  # fmt: skip
        # the estimate's engine cost is the serial start's: a 16-worker cluster has no head start
        # (--scheduler) or one of half a second in minutes of work
        costs[collection] = {"takes": len(takes), "loop": loop.median, "one": one_serial.median, "writing": writing.median,
                             "stages": {stage: spread.median for stage, spread in stages.items()}, "stage spreads": stages}
    share = lambda c, stage: 100 * c["stages"][stage] / sum(c["stages"].values())  # noqa: E731
    lines = [
        "## batch: 1 and 2 workers against a plain loop",
        "",
        f"Wall seconds, medians of {runs} rounds (after a warm-up run of the plain loop), in square brackets the spread over the "
        "rounds (min-max), every run a new process from its start to its end, as a user runs them: the plain loop "
        "a Python script calling `analyse_take` (what a worker does per take) on each file in turn, the batches "
        "`motionscope batch FILES... -o OUT --workers N --quiet` (starting and closing the `LocalCluster`, writing the three "
        "Parquet files); robust keyframes. In each round the three run in turn; the ratios are taken round by round.",
        "",
        *markdown_table(["collection", "plain loop", "batch, 1 worker", "batch, 2 workers", "1 worker / loop", "2 workers' gain",
                         "fixed cost"], rows),
        "",
        "The fixed cost is a 1-worker batch of the collection's smallest take alone: Python, numpy and the analysis "
        "imported, Dask's distributed imported, the `LocalCluster` started and closed, the tables written, the process "
        "ended: what a batch pays however few its takes, against which both goals are measured on corpora of 3-9 s of work.",
        "",
        "The head start (`motionscope.corpus.head`): in the same rounds, the batches with every take waiting for Dask's "
        "import and the cluster's start, as before it, and the seconds the head start saved (serial less head start, "
        "round by round).",
        "",
        *markdown_table(["collection", "1 worker, serial start", "2 workers, serial start", "1 worker / loop, serial start",
                         "2 workers' gain, serial start", "saved, 1 worker", "saved, 2 workers"], serial_rows),
        "",
        "What Dask alone allows a serial start, in the same rounds: the plain loop over the smallest take alone (its fixed cost: Python, "
        "numpy and the analysis imported), Python importing numpy alone, and Dask alone, with none of motionscope's "
        "analysis (a process importing `distributed`, starting a `LocalCluster` of 1 or 2 workers as a batch starts it, "
        "running one task, closing it, ending as the CLI ends, without the interpreter's teardown, which the loop pays and a "
        "batch leaves out: 0.03-0.04 s). A batch pays at least the loop's work and imports plus what Dask alone costs "
        "beyond Python and numpy, so the best 1 worker with a serial start can do is (loop + Dask alone, 1 worker - numpy "
        "alone) / loop: a goal NOT met there cannot be met by a batch whose takes wait for Dask to start (the head start "
        "analyses takes in that time). Two plain loops side "
        "by side, each a new process over every other take, show what this machine's 2 cores give 2 processes with no "
        "engine at all (in brackets: the loop's time over theirs, and once started: the loop's time less the smallest take's "
        "loop, over theirs less the same, as each of the two pays that start at the same time). "
        "A 2-worker batch pays at least that and Dask alone "
        "beyond numpy, so the most it could gain over the serial 1-worker batch beside it is that batch's time over their sum. "
        "With a head start, a 2-worker batch still starts as the plain loop over the smallest take does (Python, numpy and the "
        "analysis imported: no worker can fork before), then pays Dask alone beyond numpy, in which only the other core "
        "analyses takes; the rest of the loop's work goes at best at the two side-by-side loops' pace once started, so the "
        "most it could gain over the 1-worker batch beside it is that batch's time over "
        "(smallest take's loop + Dask alone, 2 workers - numpy alone + (loop - smallest take's loop - (Dask alone, 2 workers "
        "- numpy alone)) / that pace). "
        "docs/corpus.md, \"Batch speed on small corpora\", reads the table.",
        "",
        *markdown_table(["collection", "plain loop, smallest take", "numpy alone", "Dask alone, 1 worker", "Dask alone, 2 workers",
                         "two plain loops side by side", "least 1 worker / loop, serial start",
                         "most 2 workers could gain, serial start", "most 2 workers could gain, head start"], floors),
        "",
        f"Where a take's time goes (a plain loop in this process, each stage timed alone, {runs} rounds; writing: the three tables "
        f"of the whole batch, {runs} runs after a warm-up; the share of the medians in brackets):",
        "",
        *markdown_table(
            ["collection", "hash", "read", "keyframes", "symmetry", "writing the tables"],
            [[name, *(f"{c['stage spreads'][stage]:.2f} s ({share(c, stage):.0f} %)"
                      for stage in ("hash", "read", "keyframes", "symmetry")), f"{c['writing']:.2f} s"]
             for name, c in costs.items()],
        ),  # fmt: skip
        "",
    ]
    return lines, costs


def worker_peak_mib(takes: list[Path], folder: Path) -> float:
    """A new one-worker cluster's worker's peak RSS (MiB) after a batch of ``takes`` on it."""
    import distributed

    from motionscope.corpus.engine import LOCAL_CLUSTER

    with distributed.LocalCluster(n_workers=1, **LOCAL_CLUSTER) as cluster:
        motionscope.batch(takes, folder / f"memory-{len(takes)}.parquet", scheduler=cluster.scheduler_address)
        with distributed.Client(cluster) as client:
            (peak_kib,) = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss).values()
    return peak_kib / 1024


def memory_part(folder: Path) -> list[str]:
    takes = takes_of("bandai-1")
    peaks = {size: worker_peak_mib(takes[:size], folder) for size in MEMORY_SIZES}
    return [
        "## memory: a worker's peak as the corpus grows",
        "",
        "Bandai-1's first N takes, each batch on a new one-worker cluster: the worker's peak RSS at the end.",
        "",
        *markdown_table(["takes", "worker peak RSS (MiB)"], [[str(size), f"{mib:.0f}"] for size, mib in peaks.items()]),
        "",
    ]


def precision_at_1(table) -> tuple[float, int]:
    """Each clip's nearest among the other actors' clips by the matrix's distance (pairs
    stored once, ``reference`` before ``take``): the share of clips whose nearest has their
    class, and how many clips had a distance to another actor's clip."""
    nearest: dict[str, tuple[float, str]] = {}
    for reference, take, distance in zip(*(table.column(name).to_pylist() for name in ("reference", "take", "distance")), strict=True):
        if distance is None:
            continue
        a, b = (HDM05_NAME.fullmatch(Path(path).name) for path in (reference, take))
        if a["group"] == b["group"]:
            continue
        for query, candidate in ((reference, take), (take, reference)):
            nearest[query] = min(nearest.get(query, (float("inf"), "")), (distance, candidate))
    label = lambda path: HDM05_NAME.fullmatch(Path(path).name)["label"]  # noqa: E731
    hits = sum(label(query) == label(candidate) for query, (_, candidate) in nearest.items())
    return hits / len(nearest), len(nearest)


def match_part(folder: Path, count: int, workers: list[int]) -> list[str]:
    takes = takes_of("hdm05")[:count]
    pairs = len(takes) * (len(takes) - 1) // 2
    rows, table = [], None
    for n in workers:
        started = time.perf_counter()
        table = match_all(takes, folder / f"distances-{n}.parquet", workers=n).pairs
        rows.append([str(n), f"{time.perf_counter() - started:.0f}", f"{1000 * (time.perf_counter() - started) / pairs:.1f}"])
    lines = [
        f"## match --all: {len(takes)} HDM05 clips",
        "",
        f"`match --all` over the first {len(takes)} HDM05 clips (in name order): {pairs:,} pairs, each compared once; "
        "one run of each (no spread: a run takes minutes).",
        "",
        *markdown_table(["workers", "seconds", "ms per pair"], rows),
        "",
    ]
    if table is not None and len(takes) == len(takes_of("hdm05")):
        failed = sum(distance is None for distance in table.column("distance").to_pylist())
        p1, queries = precision_at_1(table)
        lines += [f"Precision at 1 across actors from the matrix: **{p1:.3f}** over {queries} clips ({failed} pairs could not be "
                  "compared: a clip under compare's minimum of 1 s). Pairs are stored once, `compare(earlier, later)`; "
                  "`bench_compare.py` queries each clip as the reference against every candidate.", ""]  # fmt: skip
    return lines


def estimate_part(costs: dict) -> list[str]:
    """A 10,000-take archive on a 16-worker cluster, from each collection's measured costs."""
    rows = []
    for name, c in costs.items():
        per_take = c["loop"] / c["takes"]
        engine = max(0.0, c["one"] - c["loop"]) / c["takes"]
        seconds = ARCHIVE * (per_take + engine) / CLUSTER
        shares = ", ".join(f"{stage} {100 * s / sum(c['stages'].values()):.0f} %" for stage, s in c["stages"].items())
        rows.append([name, f"{1000 * per_take:.0f}", f"{1000 * engine:.0f}", f"{seconds:.0f} s", shares,
                     f"{ARCHIVE * c['writing'] / c['takes']:.1f} s"])  # fmt: skip
    return [
        "## estimate: 10,000 takes on 16 workers",
        "",
        f"From the batch figures above (their medians): {ARCHIVE:,} takes like each collection's, spread evenly over {CLUSTER} "
        "one-thread workers "
        "(the plain loop's cost per take plus the engine's: the 1-worker batch's time over the loop's, per take, with "
        "a serial start, since a cluster of 16 has no head start (`--scheduler`) or one of half a second in minutes of "
        "work; it also spreads the cluster's start over the takes), and the tables written once at the end (the client's work, "
        "scaled by rows). Per take and in all, the archive's time is reading first.",
        "",
        *markdown_table(["takes like", "ms per take", "engine ms per take", "wall time", "where a take's time goes", "writing"], rows),
        "",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--parts", nargs="+", choices=["batch", "memory", "match"], default=["batch", "memory", "match"])
    parser.add_argument("--match-takes", type=int, default=len(takes_of("hdm05")))
    parser.add_argument("--match-workers", type=int, nargs="+", default=[1, 2])
    add_runs_option(parser, what="rounds of the batch part")
    parser.add_argument("--write-results", action="store_true", help="write the parts run into RESULTS.md")
    args = parser.parse_args()
    info = machine()
    parts: list[str] = []
    with tempfile.TemporaryDirectory() as folder:
        if "batch" in args.parts:
            start = load_average()
            lines, costs = batch_part(Path(folder), args.runs)
            parts += provenance(lines, start, info) + provenance(estimate_part(costs), start, info)
        if "memory" in args.parts:
            start = load_average()
            parts += provenance(memory_part(Path(folder)), start, info)
        if "match" in args.parts:
            start = load_average()
            parts += provenance(match_part(Path(folder), args.match_takes, args.match_workers), start, info)
    text = "\n".join([
        SECTION,
        "",
        "Each part says how, when and at which commit it was measured. "
        f"Python {info['python']}, numpy {info['numpy']}, pyarrow {info['pyarrow']}; {info['cpu']}, {info['cores']} cores, "
        f"{info['os']}.",
        "",
        *parts,
    ])  # fmt: skip
    print(text)
    if args.write_results:
        write_subsections(text, keep_head=set(args.parts) != {"batch", "memory", "match"})


def provenance(part: list[str], start_load: str, info: dict) -> list[str]:
    """A part's lines (its ``## `` heading first) with how, when and at which commit it was
    measured after the heading, and the load average from ``start_load`` to now."""
    return [*part[:2], f"`python benchmarks/bench_corpus.py {' '.join(sys.argv[1:])}`, {info['date']}, motionscope at "
            f"{commit()}. {load_note(start_load)}", "", *part[2:]]


if __name__ == "__main__":
    main()
