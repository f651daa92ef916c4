"""What writing a 3-D scene adds to a command, end to end, on the bundled fixtures.

    python3 benches/scene_cost.py [BINARY] [ROUNDS]   # from the repository root, after
                                                      # cargo build --release

Each command runs as a user runs it (a new process, the fixture read, the report printed to
/dev/null), ROUNDS times (default 60) in interleaved rounds: the command alone, then with
`--gltf F.glb`, then with `--gltf F.glb --html F.html`, each writing over its files of the
previous round. The table gives the median wall time and CPU time (user + system, of the
process) of each, and the share of the command's time with the scene that the scene takes:
(with − alone) / with. Wall times need a quiet machine; CPU times hold on a shared one.

`ctr stability` draws the S-curve sweep, which it traces only when an output needs it, so
its command alone is `--sweep S.svg` (the same sweep plotted in 2-D): the difference is then
the scene's own cost, not the sweep's.
"""

import os
import pathlib
import statistics
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "fixtures"


def cases(out):
    svg = str(out / "sweep.svg")
    return {
        "ctr shape ctr-three-tube.ron --model torsion": [
            "ctr", "shape", str(FIXTURES / "ctr-three-tube.ron"), "--model", "torsion",
        ],
        "ctr stability ctr-snapping.ron --sweep S.svg": [
            "ctr", "stability", str(FIXTURES / "ctr-snapping.ron"), "--sweep", svg,
        ],
        "hexapod move hexapod-bora-controller.ron (the demo's move)": [
            "hexapod", "move", str(FIXTURES / "hexapod-bora-controller.ron"),
            "--frame", "user", "--from", "-5,0,0,0,0,0", "--to", "3,6,2,0,4,5",
            "--speed", "5,2", "--accel", "20,10",
        ],
    }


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
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp)
        glb = ["--gltf", str(out / "scene.glb")]
        html = ["--html", str(out / "scene.html")]
        print(f"{rounds} interleaved rounds, load average {os.getloadavg()[0]:.2f}\n")
        print("| command | clock | alone | with --gltf | scene's share | with --gltf --html | scene's share |")
        print("|---|---|---|---|---|---|---|")
        for name, args in cases(out).items():
            variants = [args, args + glb, args + glb + html]
            times = [[] for _ in variants]
            for _ in range(rounds):
                for k, variant in enumerate(variants):
                    times[k].append(run(binary, variant))
            for clock, which in (("wall", 0), ("CPU", 1)):
                alone, gltf, both = (
                    statistics.median(t[which] for t in runs) * 1e3 for runs in times
                )
                share = lambda with_scene: 100 * (with_scene - alone) / with_scene
                print(
                    f"| `{name}` | {clock} | {alone:.2f} ms | {gltf:.2f} ms | {share(gltf):.1f} % "
                    f"| {both:.2f} ms | {share(both):.1f} % |"
                )


if __name__ == "__main__":
    main()
