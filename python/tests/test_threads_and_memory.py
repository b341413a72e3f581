"""Python threads render at once (the GIL is released) and get the images
one thread gets; a thousand renders leak no memory."""

import os
import threading
import time

import numpy as np

import lumina


def test_four_threads_give_the_images_of_one():
    jobs = [
        ("examples/bunny.toml", dict(size=(160, 120))),
        ("examples/teapot.toml", dict(size=(160, 120), shading="gouraud")),
        ("examples/bunny.toml", dict(size=(120, 160), shading="flat", samples=1)),
        ("examples/teapot.obj", dict(size=(100, 100), linear=True)),
    ]
    scenes = [lumina.Scene.load(path) for path, _ in jobs]
    alone = [lumina.render(s, **kw)["color"] for s, (_, kw) in zip(scenes, jobs)]
    results = {}
    barrier = threading.Barrier(len(jobs))

    def work(i):
        barrier.wait()
        out = []
        for _ in range(5):
            out.append(lumina.render(scenes[i], **jobs[i][1])["color"])
        results[i] = out

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, want in enumerate(alone):
        assert len(results[i]) == 5
        for got in results[i]:
            assert got.dtype == want.dtype and np.array_equal(got, want)


def test_the_gil_is_released_while_rendering():
    # A Python thread counts while the main thread renders a large frame:
    # with the GIL held through the render it could not count at all.
    scene = lumina.Scene.load("examples/bunny.toml")
    count, stop = [0], threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    time.sleep(0.05)
    before = count[0]
    start = time.perf_counter()
    lumina.render(scene, size=(1600, 1200), samples=2, threads=1)
    during = count[0] - before
    elapsed = time.perf_counter() - start
    stop.set()
    t.join()
    assert elapsed > 0.05, f"the render took {elapsed:.3f} s: too short to tell"
    assert during > 1000, f"the counter ran {during} times during a {elapsed:.3f} s render"


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_thousand_renders_leak_nothing():
    mesh = lumina.Mesh.load("examples/teapot.obj")
    # 128×96: an image kept per render would grow RSS by 37 MB, far past 10 %.
    doc = {"image": {"width": 128, "height": 96}, "object": [{"mesh": mesh}]}
    scene = lumina.Scene.from_dict(doc)

    def one(i):
        # Every entry point: a scene, a dict with an in-memory mesh, a path.
        kind = i % 4
        if kind == 0:
            return lumina.render(scene)["color"]
        if kind == 1:
            return lumina.render(doc)["color"]
        if kind == 2:
            return lumina.render("examples/bunny.toml", size=(128, 96), linear=True)["color"]
        return lumina.render(scene, outputs=("depth", "normals", "ids"))["depth"]

    for i in range(100):
        one(i)
    before = rss_bytes()
    start = time.perf_counter()
    for i in range(1000):
        one(i)
    after = rss_bytes()
    print(f"RSS {before / 2**20:.1f} MiB -> {after / 2**20:.1f} MiB over 1000 renders "
          f"in {time.perf_counter() - start:.1f} s")
    assert after <= before * 1.10, f"RSS grew from {before} to {after} bytes"
