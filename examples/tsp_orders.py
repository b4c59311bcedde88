"""Goal ordering on its own: the paper's GA, nearest neighbour, Held-Karp and the strong
local search, on 12 random points (where Held-Karp gives the optimum to compare with).

    python examples/tsp_orders.py
"""

import numpy as np

import multigoal


def main() -> None:
    pts = np.random.default_rng(3).random((12, 2)) * 100
    for order in ("nearest", "ga", "best", "exact"):
        tour = multigoal.order_goals(pts, order=order, seed=0)
        closed = pts[tour + tour[:1]]
        print(f"{order:8s} {np.hypot(*np.diff(closed, axis=0).T).sum():8.2f}")


if __name__ == "__main__":
    main()
