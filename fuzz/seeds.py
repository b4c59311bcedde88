"""Seed corpora of the fuzz targets, built from the project's real files.

Seeds are the files in ``tests/data`` and ``python/multigoal/data`` for the formats that ship
there (MovingAI maps and scenarios, TSPLIB), and files derived from them for the others: the
arena map as PGM/PNG/BMP images and ``.npy`` arrays, goal CSV/JSON from its scenario, plans
made on it, ROS YAML files. Inputs that once crashed a parser are kept under
``tests/data/fuzz-regressions/<target>/`` and are part of the seeds. :func:`mutations` makes
deterministic random variants for the smoke test, which runs without atheris.
"""

from __future__ import annotations

import io
import json
import random
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
TEST_DATA = ROOT / "tests" / "data"
PACKAGE_DATA = ROOT / "python" / "multigoal" / "data"
REGRESSIONS = TEST_DATA / "fuzz-regressions"

__all__ = ["REGRESSIONS", "mutations", "regressions", "ros_image", "seeds"]


def _files(*patterns: tuple[Path, str]) -> dict[str, bytes]:
    return {f"{path.parent.name}-{path.name}": path.read_bytes()
            for folder, pattern in patterns for path in sorted(folder.glob(pattern))}


def _arena() -> np.ndarray:
    """The blocked cells of the bundled arena map (49 x 49)."""
    from multigoal.io.maps import load_movingai_map

    return load_movingai_map(TEST_DATA / "movingai" / "arena.map").blocked


def _image(array: np.ndarray, fmt: str, **options: object) -> bytes:
    out = io.BytesIO()
    Image.fromarray(array).save(out, fmt, **options)
    return out.getvalue()


def _npy(array: np.ndarray, version: tuple[int, int] | None = None) -> bytes:
    out = io.BytesIO()
    if version is None:
        np.save(out, array)
    else:
        np.lib.format.write_array(out, array, version=version)
    return out.getvalue()


def ros_image() -> bytes:
    """The 6 x 4 PGM that every ROS YAML seed names (``map.pgm``): trinary grey levels."""
    pixels = np.array([[0, 254, 205, 254, 254, 0], [254, 254, 0, 205, 254, 254],
                       [205, 0, 254, 254, 0, 254], [254, 254, 254, 0, 254, 205]], dtype=np.uint8)
    return _image(pixels, "PPM")


def _images() -> dict[str, bytes]:
    free = np.where(_arena(), 0, 255).astype(np.uint8)
    plain = f"P2\n{free.shape[1]} {free.shape[0]}\n255\n".encode() + "\n".join(
        " ".join(str(v) for v in row) for row in free[:8]).encode()
    rgba = np.dstack([free, free, free, np.full_like(free, 255)])
    return {"arena.pgm": _image(free, "PPM"), "arena-L.png": _image(free, "PNG"),
            "arena-1.png": _image(free > 0, "PNG"), "arena-rgba.png": _image(rgba, "PNG"),
            "arena-16.png": _image(free.astype(np.uint16) * 257, "PNG"), "arena.bmp": _image(free, "BMP"),
            "arena-plain-rows.pgm": plain.replace(f" {free.shape[0]}\n".encode(), b" 8\n", 1), "ros.pgm": ros_image()}


def _npys() -> dict[str, bytes]:
    blocked = _arena()
    return {"arena-bool.npy": _npy(blocked), "arena-u8.npy": _npy(blocked.astype(np.uint8)),
            "arena-f32.npy": _npy(blocked.astype(np.float32)), "arena-i64-fortran.npy": _npy(np.asfortranarray(
                blocked.astype(np.int64))), "arena-v2.npy": _npy(blocked[:10, :10], version=(2, 0))}


def _ros_yamls() -> dict[str, bytes]:
    docs = {
        "trinary": "image: map.pgm\nresolution: 0.050000\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        "scale": "image: ./map.pgm\nmode: scale\nresolution: 5e-2\norigin: [0, 0, 0.25]\nnegate: 1\n",
        "raw": "# a map\nimage: map.pgm\nmode: raw\nresolution: 1\norigin: [0.0, 0.0, 0.0]\n",
        "flow": "{image: map.pgm, resolution: 0.1, origin: [1, 2, 3], occupied_thresh: 0.9, free_thresh: 0.1}\n",
    }
    return {f"{name}.yaml": text.encode() for name, text in docs.items()}


def _scen_goals() -> list[tuple[int, int]]:
    lines = (TEST_DATA / "movingai" / "arena.map.scen").read_text().splitlines()[1:21]
    return [(int(f[6]), int(f[7])) for f in (line.split("\t") for line in lines)]


def _goal_csvs() -> dict[str, bytes]:
    goals = _scen_goals()
    body = "".join(f"{x},{y}\n" for x, y in goals)
    return {"header.csv": ("x,y\n" + body).encode(), "plain.csv": body.encode(),
            "yx.csv": ("y,x\n" + "".join(f"{y},{x}\n" for x, y in goals)).encode(),
            "comments.txt": ("# goals\n\nX Y\n" + "".join(f"{x} {y}  # goal\n" for x, y in goals[:5])).encode(),
            "crlf.csv": ("goal_x, goal_y\r\n" + body.replace("\n", "\r\n")).encode()}


def _goal_jsons() -> dict[str, bytes]:
    goals = [list(g) for g in _scen_goals()]
    return {"pairs.json": json.dumps(goals).encode(),
            "object.json": json.dumps({"goals": goals, "map": "arena.map"}, indent=1).encode(),
            "xy.json": json.dumps([{"x": x, "y": y} for x, y in goals[:5]]).encode()}


def _plans() -> dict[str, bytes]:
    import multigoal

    grid = multigoal.OccupancyGrid.load(TEST_DATA / "movingai" / "arena.map")
    goals = multigoal.random_goals(grid, 3, seed=1)
    single = multigoal.plan(grid, goals, seed=1).to_dict()
    fleet = multigoal.plan(grid, goals, robots=2, mode="split", seed=1).to_dict()
    exact = multigoal.plan(grid, goals[:2], planner="exact", seed=1).to_dict()
    return {name: json.dumps(doc, indent=1 if name == "single.json" else None).encode()
            for name, doc in (("single.json", single), ("fleet.json", fleet), ("exact.json", exact))}


def _builders() -> dict[str, object]:
    movingai = TEST_DATA / "movingai"
    tsplib = TEST_DATA / "tsplib"
    return {
        "movingai": lambda: _files((movingai, "*.map"), (PACKAGE_DATA, "*.map")),
        "scen": lambda: _files((movingai, "*.scen")),
        "ros_yaml": _ros_yamls,
        "image": _images,
        "npy": _npys,
        "tsplib": lambda: _files((tsplib, "*.tsp")),
        "tsplib_tour": lambda: {**_files((tsplib, "*.tour")),
                                "bestSolutions.txt": b"eil51 : 426\nberlin52 : 7542\n"},
        "goals_csv": _goal_csvs,
        "goals_json": _goal_jsons,
        "plan": _plans,
    }


def regressions(target: str) -> dict[str, bytes]:
    """Inputs that once crashed ``target`` (``tests/data/fuzz-regressions/<target>/``)."""
    folder = REGRESSIONS / target
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()} if folder.is_dir() else {}


def seeds(target: str) -> dict[str, bytes]:
    """The seed corpus of ``target``: file name -> contents (regressions included)."""
    built = _builders()[target]()  # type: ignore[operator]
    return {**built, **{f"regression-{k}": v for k, v in regressions(target).items()}}


#: Byte strings that parsers treat specially, spliced in by :func:`mutations`.
_TOKENS = [b"[", b"]", b"{", b"}", b'"', b"\\", b"\n", b"\r\n", b"\x00", b"\xff", b"#", b",", b":", b"-1", b"0",
           b"nan", b"inf", b"-inf", b"1e999", b"99999999999999999999", b"9" * 5000, b"&a ", b"*a", b"!!python/none",
           b"NaN", b"Infinity", b"true", b"null", b"map\n", b"height 99999\n", b"DIMENSION : 1000000000000\n",
           b"EOF\n", b"-1\n", b"\xef\xbb\xbf", b"\t", b" " * 64, b"[" * 200, b"x,y\n", b"y,x\n"]


def mutations(corpus: dict[str, bytes], count: int, seed: int) -> Iterator[bytes]:
    """``count`` deterministic random variants of the corpus' inputs: bytes flipped, replaced,
    inserted, deleted, repeated or spliced from another input, one to four edits each."""
    rng = random.Random(seed)
    inputs = [corpus[k] for k in sorted(corpus)]
    for _ in range(count):
        data = bytearray(rng.choice(inputs))
        for _ in range(rng.randint(1, 4)):
            _mutate(data, rng, inputs)
        yield bytes(data)


def _mutate(data: bytearray, rng: random.Random, inputs: list[bytes]) -> None:
    """One random edit of ``data`` in place."""
    pos = rng.randrange(len(data) + 1)
    kind = rng.randrange(7)
    if kind == 0 and data:
        data[min(pos, len(data) - 1)] ^= 1 << rng.randrange(8)
    elif kind == 1 and data:
        data[min(pos, len(data) - 1)] = rng.randrange(256)
    elif kind == 2:
        data[pos:pos] = rng.choice(_TOKENS)
    elif kind == 3:
        del data[pos:pos + rng.randint(1, 64)]
    elif kind == 4:
        chunk = bytes(data[pos:pos + rng.randint(1, 32)])
        data[pos:pos] = chunk * rng.randint(2, 50)
    elif kind == 5:
        other = rng.choice(inputs)
        start = rng.randrange(len(other) + 1)
        data[pos:] = other[start:start + rng.randint(0, 256)]
    else:
        del data[pos:]
