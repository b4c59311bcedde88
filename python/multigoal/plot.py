"""Plots of maps, plans and BNM potentials with matplotlib (optional: ``pip install multigoal[plot]``).

Conventions: cell ``(x, y)`` is column ``x``, row ``y``; its centre is drawn at the point
``(x, y)`` and its square spans ``[x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]``; row 0 is at the
top, as in an image (the y axis points down). Blocked cells are black, free cells white.

matplotlib is imported only when a function here is called, never at import time. Figures
are built with :class:`matplotlib.figure.Figure` (no pyplot, no global state, no GUI backend
needed): every function returns its figure and nothing is shown or printed. Pass ``ax`` to
draw into an existing Axes instead; its figure is returned.

Artists of :func:`plot_plan` carry a ``gid`` naming what they show: ``map``, ``goals``,
``goal-label``, ``tour``, ``initial-path``, ``final-path`` and ``failed``.
"""

from __future__ import annotations

from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .exceptions import InvalidParameterError
from .io._files import replacing
from .options import choices

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .grid import OccupancyGrid
    from .plan import Plan, RobotPlan

__all__ = ["animate_fleet", "draw_grid", "plot_plan", "plot_potential", "positions_at", "potential_field",
           "save_figure"]

#: Potentials of :func:`potential_field`: the core's choices of the ``potential`` option.
_POTENTIALS = choices("potential")
_MISSING = "plotting needs matplotlib: pip install multigoal[plot]"
_TOUR_COLOUR, _PATH_COLOUR, _FAILED_COLOUR = "tab:red", "tab:blue", "grey"


def _matplotlib() -> Any:
    """The ``matplotlib`` package, imported on first use.

    :raises ImportError: with an install hint when matplotlib is missing.
    """
    try:
        import matplotlib
        import matplotlib.colors
        import matplotlib.figure
        import matplotlib.lines
    except ImportError:
        raise ImportError(_MISSING) from None
    return matplotlib


def _figure(ax: Axes) -> Figure:
    """The figure that holds ``ax`` (the top-level one if ``ax`` is in a subfigure)."""
    fig = ax.get_figure(root=True)
    assert fig is not None  # every Axes drawn here belongs to a figure
    return fig


def _new_axes(width: int, height: int, ax: Axes | None) -> Axes:
    """``ax``, or the single Axes of a new headless figure sized to the map's aspect."""
    if ax is not None:
        return ax
    mpl = _matplotlib()
    aspect = height / max(width, 1)
    size = (7.0, float(np.clip(7.0 * aspect, 2.5, 10.0)))
    axes: Axes = mpl.figure.Figure(figsize=size, layout="constrained").add_subplot()
    return axes


# --------------------------------------------------------------------------------------- map


def draw_grid(ax: Axes, grid: OccupancyGrid) -> Figure:
    """Draw the map on ``ax``: blocked cells black, free cells white, one pixel per cell.

    The image extent is ``(-0.5, w - 0.5, h - 0.5, -0.5)``: cell centres land on integer
    coordinates and row 0 is at the top (``ax.get_ylim()[0] > ax.get_ylim()[1]``). The aspect
    is equal. Returns the figure of ``ax``.
    """
    mpl = _matplotlib()
    w, h = grid.width, grid.height
    cmap = mpl.colors.ListedColormap(["white", "black"])
    ax.imshow(grid.blocked.astype(np.uint8), cmap=cmap, vmin=0, vmax=1, interpolation="nearest", origin="upper",
              extent=(-0.5, w - 0.5, h - 0.5, -0.5), zorder=0, gid="map")
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (column)")
    ax.set_ylabel("y (row)")
    return _figure(ax)


# -------------------------------------------------------------------------------------- plan


def _joined(parts: Sequence[np.ndarray]) -> np.ndarray:
    """Polylines joined into one ``(k, 2)`` array: a part starting where the previous one ended
    shares that point; otherwise a NaN row separates them (matplotlib leaves a gap there)."""
    rows: list[np.ndarray] = []
    for part in (np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in parts):
        if not len(part):
            continue
        if rows and np.array_equal(rows[-1][-1], part[0]):
            part = part[1:]
        elif rows:
            rows.append(np.full((1, 2), np.nan))
        rows.append(part)
    return np.vstack(rows) if rows else np.zeros((0, 2))


def _tour_points(plan: Plan, robot: RobotPlan) -> np.ndarray:
    """The robot's start, then its goals in tour order, closed back to the first point."""
    goals = np.asarray(plan.goals, dtype=np.float64).reshape(-1, 2)[list(robot.tour)]
    start = np.asarray(robot.start, dtype=np.float64).reshape(1, 2)
    if not len(goals) or not np.array_equal(goals[0], start[0]):
        goals = np.vstack([start, goals])
    return np.vstack([goals, goals[:1]])


def _selected(plan: Plan, robot: int | None) -> list[RobotPlan]:
    """All robots (``robot=None``) or the one whose ``id`` is ``robot``."""
    if robot is None:
        return list(plan.robots)
    chosen = [r for r in plan.robots if r.id == robot]
    if not chosen:
        ids = ", ".join(str(r.id) for r in plan.robots)
        raise InvalidParameterError(f"no robot {robot!r} in the plan (robots: {ids})", name="robot", value=robot)
    return chosen


def _colours(robots: list[RobotPlan]) -> dict[int, tuple[str, str]]:
    """(tour colour, path colour) per robot id: red/blue for one robot, else tab10 by id."""
    if len(robots) == 1:
        return {robots[0].id: (_TOUR_COLOUR, _PATH_COLOUR)}
    return {r.id: (f"C{r.id % 10}", f"C{r.id % 10}") for r in robots}


def _label(text: str, seen: set[str]) -> str:
    """``text`` the first time (a legend entry), ``_nolegend_`` afterwards."""
    if text in seen:
        return "_nolegend_"
    seen.add(text)
    return text


def _draw_goals(ax: Axes, plan: Plan, robot: RobotPlan, colour: str, show_order: bool) -> None:
    """The robot's goals as filled circles, labelled with their 1-based tour position."""
    pts = np.asarray(plan.goals, dtype=np.float64).reshape(-1, 2)[list(robot.tour)]
    ax.plot(pts[:, 0], pts[:, 1], linestyle="none", marker="o", markersize=6, color=colour,
            markeredgecolor="black", zorder=5, label="_nolegend_", gid="goals")
    if show_order:
        for pos, (x, y) in enumerate(pts, start=1):
            ax.annotate(str(pos), (x, y), xytext=(4, 4), textcoords="offset points", fontsize=8, zorder=6,
                        gid="goal-label")


def _draw_segments(ax: Axes, robot: RobotPlan, colour: str, show_initial: bool, show_path: bool,
                   seen: set[str]) -> None:
    """The IFP (thin, dotted waypoints), the final path (thick) and failed segments (dotted grey)."""
    initial = _joined([s.initial_path for s in robot.segments if s.initial_path is not None])
    if show_initial and len(initial):
        ax.plot(initial[:, 0], initial[:, 1], color=colour, linewidth=0.8, marker="o", markersize=2.5, alpha=0.8,
                zorder=2, label=_label("initial path", seen), gid="initial-path")
    if not show_path:
        return
    final = _joined([s.path for s in robot.segments if s.status != "failed"])
    if len(final):
        ax.plot(final[:, 0], final[:, 1], color=colour, linewidth=2.5, zorder=3,
                label=_label("final path", seen), gid="final-path")
    for seg in (s for s in robot.segments if s.status == "failed"):
        a, b = np.asarray(seg.from_, dtype=np.float64), np.asarray(seg.to, dtype=np.float64)
        line = np.vstack([a, (a + b) / 2, b])
        ax.plot(line[:, 0], line[:, 1], color=_FAILED_COLOUR, linestyle=":", linewidth=1.5, marker="x",
                markevery=[1], markersize=8, zorder=3, label=_label("failed", seen), gid="failed")


def _default_title(plan: Plan) -> str:
    """E.g. ``20 goals, length 123.4 cells (ga + bnm + pem)``, plus robots and failures."""
    s = plan.settings
    text = f"{len(plan.goals)} goals, length {plan.length:.1f} cells"
    if len(plan.robots) > 1:
        text += f", {len(plan.robots)} robots"
    failed = plan.count("failed")
    if failed:
        text += f", {failed} failed"
    if s.get("starts") is not None:  # fleets: the mode and the makespan say more than the planner
        return text + f", {s.get('mode', '?')}, makespan {plan.makespan:.1f}"
    return text + f" ({s.get('order', '?')} + {s.get('planner', '?')} + {s.get('enhance', '?')})"


def _legend(ax: Axes, robots: list[RobotPlan]) -> None:
    """Legend of what was drawn; for several robots also one colour entry per robot."""
    mpl = _matplotlib()
    handles, labels = ax.get_legend_handles_labels()
    if len(robots) > 1:
        for r in robots:
            handles.append(mpl.lines.Line2D([], [], color=f"C{r.id % 10}", linewidth=4))
            labels.append(f"robot {r.id}")
    if handles:
        ax.legend(handles, labels, loc="best", fontsize=8, framealpha=0.85)


def plot_plan(grid: OccupancyGrid, plan: Plan, *, robot: int | None = None, show_order: bool = True,
              show_tour: bool = True, show_initial: bool = True, show_path: bool = True, title: str | None = None,
              ax: Axes | None = None) -> Figure:
    """A plan on its map, like Figure 9 of the paper.

    Drawn: the map; each goal as a filled circle labelled with its 1-based position in the
    tour (``"1"`` is the start; ``show_order``); the tour as a dashed polyline through the
    goals in tour order, closed (``show_tour``); the BNM initial feasible paths as a thin line
    with small circles at the waypoints (``show_initial``; only segments that have one); the
    final paths as a thick line (``show_path``); failed segments as a dotted grey straight
    line between their endpoints with an ``x`` at the middle; a fleet robot's start as a square.
    Paths of consecutive segments are joined into one line per robot (a gap where they do not meet).

    One robot: red tour, blue paths. Several robots (``robot=None`` draws all, an id draws
    that one): each robot in its tab10 colour ``C{id}``, same styles. The legend lists only
    what is drawn. ``title`` defaults to goals, length and methods from ``plan.settings``.

    :raises InvalidParameterError: if ``robot`` is not a robot id of the plan, or the plan
        was made on a map of another size.
    """
    if (plan.map.width, plan.map.height) != (grid.width, grid.height):
        raise InvalidParameterError(f"the plan is for a {plan.map.width}x{plan.map.height} map, the grid is "
                                    f"{grid.width}x{grid.height}", name="grid", value=grid)
    robots = _selected(plan, robot)
    ax = _new_axes(grid.width, grid.height, ax)
    draw_grid(ax, grid)
    colours, seen = _colours(robots), set[str]()
    for r in robots:
        tour_colour, path_colour = colours[r.id]
        if show_tour and r.tour:
            pts = _tour_points(plan, r)
            ax.plot(pts[:, 0], pts[:, 1], color=tour_colour, linestyle="--", linewidth=1.2, zorder=4,
                    label=_label("tour", seen), gid="tour")
        _draw_segments(ax, r, path_colour, show_initial, show_path, seen)
        _draw_goals(ax, plan, r, tour_colour, show_order)
        if plan.settings.get("starts") is not None:  # a fleet robot starts off its goals
            ax.plot([r.start[0]], [r.start[1]], linestyle="none", marker="s", markersize=7, color=tour_colour,
                    markeredgecolor="black", zorder=5, label=_label("start", seen), gid="start")
    _legend(ax, robots)
    ax.set_title(_default_title(plan) if title is None else title)
    return _figure(ax)


# --------------------------------------------------------------------------------- potential


def _point(name: str, value: Any) -> tuple[float, float]:
    arr = np.asarray(value, dtype=np.float64).reshape(-1)
    if arr.size != 2 or not np.all(np.isfinite(arr)):
        raise InvalidParameterError(f"{name} must be a point x,y, got {value!r}", name=name, value=value)
    return float(arr[0]), float(arr[1])


def potential_field(width: int, height: int, g1: Any, g2: Any, potential: str = "paper",
                    weight: float = 0.5) -> np.ndarray:
    """The BNM potential E of the segment ``g1 -> g2`` at every cell centre, ``(height, width)``.

    ``out[y, x]`` is E at the point ``(x, y)``. With ``d_p`` the distance to ``g2`` and ``d_l``
    the distance to the line through ``g1`` and ``g2`` (``a x + b y + c = 0`` with
    ``a = y1 - y2``, ``b = x2 - x1``, ``c = x1 y2 - x2 y1``; ``d_l = 0`` if ``g1 == g2``):

    - ``paper``: ``E = d_p + weight * d_l``;
    - ``euclidean``: ``E = d_p``;
    - ``literal`` (the printed Eq. 2-3): ``s = sqrt(max(0, d_p^2 - d_l^2))``, ``D = |g1 g2|``,
      ``E = sqrt((s / D)^2 + d_l^2)`` (``E = d_p`` if ``D = 0``).

    :raises InvalidParameterError: for an unknown potential, a bad point or weight.
    """
    if potential not in _POTENTIALS:
        raise InvalidParameterError(f"unknown potential {potential!r} (choose from {', '.join(_POTENTIALS)})",
                                    name="potential", value=potential)
    if not np.isfinite(weight):
        raise InvalidParameterError(f"weight must be a finite number, got {weight!r}", name="weight", value=weight)
    (x1, y1), (x2, y2) = _point("g1", g1), _point("g2", g2)
    xs, ys = np.meshgrid(np.arange(int(width), dtype=np.float64), np.arange(int(height), dtype=np.float64))
    d_p = np.hypot(xs - x2, ys - y2)
    a, b, c = y1 - y2, x2 - x1, x1 * y2 - x2 * y1
    norm = np.hypot(a, b)
    d_l = np.abs(a * xs + b * ys + c) / norm if norm > 0 else np.zeros_like(d_p)
    if potential == "euclidean" or (potential == "literal" and norm == 0):
        return d_p
    if potential == "paper":
        return d_p + weight * d_l
    s = np.sqrt(np.maximum(0.0, d_p**2 - d_l**2))
    field: np.ndarray = np.sqrt((s / norm) ** 2 + d_l**2)
    return field


def _levels(field: np.ndarray, levels: int | Sequence[float]) -> np.ndarray:
    """Contour values: ``levels`` evenly spaced values strictly between the field's minimum and
    maximum for an int, else the given values inside that range (empty for a flat field)."""
    lo, hi = float(field.min()), float(field.max())
    if isinstance(levels, (int, np.integer)) and not isinstance(levels, bool):
        if levels < 1:
            raise InvalidParameterError(f"levels must be at least 1, got {levels}", name="levels", value=levels)
        values = np.linspace(lo, hi, int(levels) + 2)[1:-1]
    else:
        values = np.unique(np.asarray(levels, dtype=np.float64).reshape(-1))
    return values[(values > lo) & (values < hi)] if hi > lo else np.zeros(0)


def plot_potential(grid: OccupancyGrid, g1: Any, g2: Any, *, potential: str = "paper", weight: float = 0.5,
                   levels: int | Sequence[float] = 20, title: str | None = None, ax: Axes | None = None) -> Figure:
    """The map with contour lines of the BNM potential E of the segment ``g1 -> g2`` over all
    cell centres (see :func:`potential_field`), like Figure 2 of the paper; ``g1`` is marked
    by a green square, ``g2`` (where E is 0) by a red star. ``levels`` is the number of
    contour lines, evenly spaced strictly between the minimum and maximum of E, or their values.

    :raises InvalidParameterError: for an unknown potential, a bad point, weight or ``levels < 1``.
    """
    field = potential_field(grid.width, grid.height, g1, g2, potential, weight)
    (x1, y1), (x2, y2) = _point("g1", g1), _point("g2", g2)
    ax = _new_axes(grid.width, grid.height, ax)
    draw_grid(ax, grid)
    values = _levels(field, levels)
    if len(values):
        xs, ys = np.arange(grid.width), np.arange(grid.height)
        ax.contour(xs, ys, field, levels=values, cmap="viridis", linewidths=0.9, zorder=2, gid="potential")
    ax.plot([x1], [y1], linestyle="none", marker="s", markersize=8, color="tab:green", markeredgecolor="black",
            zorder=5, label="g1 (from)", gid="g1")
    ax.plot([x2], [y2], linestyle="none", marker="*", markersize=13, color="tab:red", markeredgecolor="black",
            zorder=5, label="g2 (to)", gid="g2")
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    if title is None:
        title = f"potential {potential!r}" + (f" (w = {weight:g})" if potential == "paper" else "")
        title += f": ({x1:g}, {y1:g}) -> ({x2:g}, {y2:g})"
    ax.set_title(title)
    return _figure(ax)


# ---------------------------------------------------------------------------------------- io


def save_figure(fig: Figure, path: str | PathLike[str], dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` (the format follows the suffix, e.g. ``.png``, ``.svg``,
    ``.pdf``), creating missing parent folders. The file is written in one step (a temporary file
    renamed into place), so an interrupted call leaves no partial picture. Returns the path written."""
    target = Path(path)
    with replacing(target) as temp:
        fig.savefig(temp, dpi=dpi)
    return target


# --------------------------------------------------------------------------------- animation


def positions_at(plan: Plan, t: float) -> np.ndarray:
    """``(robots, 2)`` positions of every robot at time ``t`` along its trajectory (parked
    before its first and after its last point; a robot without a trajectory stays at its start)."""
    out: list[Any] = []
    for r in plan.robots:
        traj = r.trajectory
        if traj is None or len(traj) == 0:
            out.append(np.asarray(r.start, dtype=np.float64))
            continue
        out.append([np.interp(t, traj[:, 0], traj[:, 1]), np.interp(t, traj[:, 0], traj[:, 2])])
    return np.asarray(out, dtype=np.float64).reshape(-1, 2)


def animate_fleet(grid: OccupancyGrid, plan: Plan, path: str | PathLike[str], *, fps: int = 12,
                  max_frames: int = 150, dpi: int = 80) -> Path:
    """Write an animated GIF of a fleet plan: the map and the robots' final paths, and every
    robot as a disk of its radius moving along its trajectory, from t = 0 to the makespan in at
    most ``max_frames`` frames. The static picture is drawn once and the disks over it, so it is
    quick. Returns the path written."""
    mpl = _matplotlib()
    import matplotlib.patches
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig = plot_plan(grid, plan, show_initial=False, show_order=False, show_tour=False,
                    title=f"{len(plan.robots)} robots, makespan {plan.makespan:.1f}")
    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.axes[0]
    radius = float(plan.settings.get("robot_radius", 0.5)) or 0.5
    colours = mpl.colormaps["tab10"]
    disks = [matplotlib.patches.Circle((0, 0), radius, color=colours(k % 10), zorder=5, animated=True)
             for k in range(len(plan.robots))]
    for disk in disks:
        ax.add_patch(disk)
    clock = ax.text(0.01, 0.99, "", transform=ax.transAxes, va="top", fontsize=9, animated=True)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    frames = []
    for t in np.linspace(0.0, plan.makespan, max(2, min(max_frames, int(np.ceil(plan.makespan * 2)) + 1))):
        canvas.restore_region(background)
        for disk, p in zip(disks, positions_at(plan, float(t)), strict=True):
            disk.center = (float(p[0]), float(p[1]))
            ax.draw_artist(disk)
        clock.set_text(f"t = {t:.1f}")
        ax.draw_artist(clock)
        canvas.blit(fig.bbox)
        frames.append(Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba())).convert("RGB"))
    target = Path(path)
    with replacing(target) as temp:
        frames[0].save(temp, save_all=True, append_images=frames[1:], duration=int(1000 / fps), loop=0)
    return target
