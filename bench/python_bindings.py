"""Python bindings' overhead and batch scaling, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bindings.py [--repeat 200] [--batch 64]

1. Scene.grasp against the same call in C++ (Scene._bench_grasp: the start from the
   request, sim::execute_grasp, sim::read_tactile, in a C++ loop): the ratio of the mean
   seconds per grasp, measured in alternating rounds; the best round of each is compared,
   so the other load on the machine counts least.
2. Scene.grasp_batch on 2 threads against 1 thread (the same grasps, alternating rounds,
   the best of each): the speed-up, and the CPU seconds per wall second of the 2-thread
   batches (near 2 when nothing else competes for the cores).
Prints one JSON object.
"""
import argparse
import json
import os
import resource
import time

import numpy as np

import tactigrasp as tg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="snapple_bottle")
    parser.add_argument("--repeat", type=int, default=200, help="grasps per timing round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--batch", type=int, default=64, help="grasps per batch")
    args = parser.parse_args()

    scene = tg.Scene(tg.load_hand("barrett_bh8_280"), tg.load_object(args.object))
    direction = (1.0, 0.0, 0.0)
    scene.grasp(approach_dir=direction)  # warm caches
    py_rounds, cpp_rounds = [], []
    for _ in range(args.rounds):
        t0 = time.perf_counter()
        for _ in range(args.repeat):
            scene.grasp(approach_dir=direction)
        py_rounds.append((time.perf_counter() - t0) / args.repeat)
        cpp_rounds.append(scene._bench_grasp(direction, args.repeat))

    rng = np.random.default_rng(1)
    dirs = rng.normal(size=(args.batch, 3))
    dirs[:, 2] = 0.3 * np.abs(dirs[:, 2])
    batch, cpu = {}, {}
    scene.grasp_batch(dirs[:2], threads=2)  # the second thread's scene copy, kept between calls
    for threads in (1, 2) * args.rounds:
        r0, t0 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
        scene.grasp_batch(dirs, threads=threads)
        wall, r1 = time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_SELF)
        batch.setdefault(threads, []).append(wall)
        cpu.setdefault(threads, []).append((r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime) / wall)

    py, cpp = min(py_rounds), min(cpp_rounds)
    print(json.dumps({
        "object": args.object,
        "grasp_seconds_python": py,
        "grasp_seconds_cpp": cpp,
        "overhead_ratio": py / cpp,
        "batch": args.batch,
        "batch_seconds_1_thread": min(batch[1]),
        "batch_seconds_2_threads": min(batch[2]),
        "batch_speedup_2_threads": min(batch[1]) / min(batch[2]),
        # CPU seconds per wall second of the 2-thread batches: near 2 when both threads ran.
        "batch_cpu_per_wall_2_threads": max(cpu[2]),
        "cores": os.cpu_count(),
        "load_average": os.getloadavg()[0],
    }, indent=2))


if __name__ == "__main__":
    main()
