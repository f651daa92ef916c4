"""Seeded uniform random feasible `--actuations` rows of fixtures/ctr-three-tube.ron (the
the 10 000-row batch of docs/benchmarks.md): rotations uniform in (-pi, pi), translations
uniform over the feasible set (tips t_0 = u_0 L_0, t_i = t_{i-1} + u_i (L_i - L_{i-1}),
beta_i = t_i - L_i).

    python3 benches/random_rows.py [ROWS=10000] [SEED=19] > rows.csv
"""
import math
import random
import sys

rows = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 19)
lengths = [0.16, 0.20, 0.26]  # straight + curved length of each tube (m)
print("rotation_0,rotation_1,rotation_2,translation_0,translation_1,translation_2")
for _ in range(rows):
    rotations = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    tips = [rng.random() * lengths[0]]
    for i in (1, 2):
        tips.append(tips[-1] + rng.random() * (lengths[i] - lengths[i - 1]))
    translations = [tips[i] - lengths[i] for i in range(3)]
    print(",".join(repr(x) for x in rotations + translations))
