"""What writing a 3-D scene adds to a command, end to end, on the bundled fixtures.

    python3 benches/scene_cost.py [BINARY] [ROUNDS]   # from the repository root, after
                                                      # cargo build --release

Each command runs as a user runs it (a new process, the fixture read, the report printed to
/dev/null), ROUNDS times (default 60) in interleaved rounds, in these variants:

- alone;
- `--gltf F.glb`, replacing the file of the previous round;
- `--gltf F.glb --html F.html`, the same;
- `--gltf` to a new file each round (no file replaced);
- `--gltf` on tmpfs (`/dev/shm`, where there is one);
- the command's own 2-D figure (`--svg`), for comparison.

The table gives, for the wall clock and for the CPU time (user + system, of the process),
the median of each variant and what it adds to the command alone, with the share of the
command's time with the scene that the scene takes: (with − alone) / with. Wall times need a
quiet machine; CPU times hold better on a shared one.

`ctr stability` draws the S-curve sweep, which it traces only when an output needs it, so
its command alone is `--sweep S.svg` (the same sweep plotted in 2-D): the difference is then
the scene's own cost, not the sweep's; it has no further figure to compare with.
"""

import os
import pathlib
import statistics
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "fixtures"
TMPFS = pathlib.Path("/dev/shm")


def cases(out):
    """(name, command alone, its 2-D figure option or None)."""
    return [
        (
            "ctr shape ctr-three-tube.ron --model torsion",
            ["ctr", "shape", str(FIXTURES / "ctr-three-tube.ron"), "--model", "torsion"],
            ["--svg", str(out / "figure.svg")],
        ),
        (
            "ctr stability ctr-snapping.ron --sweep S.svg",
            ["ctr", "stability", str(FIXTURES / "ctr-snapping.ron"), "--sweep",
             str(out / "sweep.svg")],
            None,
        ),
        (
            "hexapod move hexapod-bora-controller.ron (the demo's move)",
            ["hexapod", "move", str(FIXTURES / "hexapod-bora-controller.ron"),
             "--frame", "user", "--from", "-5,0,0,0,0,0", "--to", "3,6,2,0,4,5",
             "--speed", "5,2", "--accel", "20,10"],
            ["--svg", str(out / "figure.svg")],
        ),
    ]


def run(binary, args):
    """Wall time and CPU time (user + system) of one run, in seconds."""
    start = time.perf_counter()
    pid = os.posix_spawn(
        binary,
        [binary, *args],
        os.environ,
        file_actions=[(os.POSIX_SPAWN_OPEN, 1, "/dev/null", os.O_WRONLY, 0)],
    )
    _, status, usage = os.wait4(pid, 0)
    elapsed = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(args)} failed")
    return elapsed, usage.ru_utime + usage.ru_stime


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target/release/microkin")
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 60
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory(
        dir=TMPFS if TMPFS.is_dir() else None
    ) as fast:
        out, fast = pathlib.Path(tmp), pathlib.Path(fast)
        glb = ["--gltf", str(out / "scene.glb")]
        html = ["--html", str(out / "scene.html")]
        labels = ["--gltf", "--gltf --html", "--gltf, new file", "--gltf on tmpfs", "--svg"]
        print(f"{rounds} interleaved rounds, load average {os.getloadavg()[0]:.2f}\n")
        print("| command | clock | alone | " + " | ".join(labels) + " |")
        print("|---|---|---|" + "---|" * len(labels))
        for name, args, figure in cases(out):
            variants = {
                "--gltf": lambda k: args + glb,
                "--gltf --html": lambda k: args + glb + html,
                "--gltf, new file": lambda k: args + ["--gltf", str(out / f"new-{k}.glb")],
                "--gltf on tmpfs": lambda k: args + ["--gltf", str(fast / "scene.glb")],
            }
            if figure:
                variants["--svg"] = lambda k: args + figure
            times = {label: [] for label in ["alone", *variants]}
            for k in range(rounds):
                times["alone"].append(run(binary, args))
                for label, variant in variants.items():
                    times[label].append(run(binary, variant(k)))
            for clock, which in (("wall", 0), ("CPU", 1)):
                median = {
                    label: statistics.median(t[which] for t in runs) * 1e3
                    for label, runs in times.items()
                }
                alone = median["alone"]
                cells = []
                for label in labels:
                    if label not in median:
                        cells.append("")
                        continue
                    extra = median[label] - alone
                    cells.append(f"+{extra:.2f} ms ({100 * extra / median[label]:.1f} %)")
                print(f"| `{name}` | {clock} | {alone:.2f} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
