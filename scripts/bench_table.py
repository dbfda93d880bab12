#!/usr/bin/env python3
"""Prints the medians of every benchmark JSON under a folder, with the targets of the issues.

TARGETS: a benchmark's median must be at most the given milliseconds.
RATIOS: median(reference) / median(ours) must be at least the given factor (same run).
"""
import glob
import json
import os
import sys

TARGETS = {
    "BM_DepthImageEncoderRing": 0.1,
    "BM_DepthImageEncoderElevation": 0.1,
    "BM_VelodyneRevolutionEmbree": 10.0,
    "BM_EnvironmentStepTraining16x256": 1.0,
    "BM_GridInsertVlp16Scan": 2.0,
    "BM_LocalMapExtraction": 0.5,
    "BM_PaperForwardInt8": 5.0,
    "BM_CompactForwardFp32": 0.5,
    "BM_DdqnUpdateCompactBatch64": 40.0,
    "BM_ExplorationEnvStepCompact": 2.0,  # >= 500 steps/s
}
# CPU_TARGETS: a benchmark's median CPU time must be at most the given milliseconds (speeds that
# issues state per CPU second). Issue 11: evaluate on env-1 at least 20 x real time per CPU
# second, i.e. its 20 s of sim time in at most 1 s of CPU.
CPU_TARGETS = {
    "BM_EvaluateEnv1/iterations:1": 1000.0,
}
RATIOS = [
    ("BM_PclRangeImageSpherical", "BM_DepthImageEncoderRing", 10.0),
    ("BM_PclRangeImageSpherical", "BM_DepthImageEncoderElevation", 10.0),
    ("BM_VelodyneRevolutionBulletRayTest/iterations:3", "BM_VelodyneRevolutionEmbree", 10.0),
    ("BM_OctoMapInsertVlp16Scan", "BM_GridInsertVlp16Scan", 1.0),
    ("BM_GridInsertReference", "BM_GridInsertVlp16Scan", 10.0),
    ("BM_LocalMapExtractionReference", "BM_LocalMapExtraction", 1.0),
    # ours / OpenCV dnn <= 0.5, i.e. OpenCV / ours >= 2.
    ("BM_OpenCvPaperForward", "BM_PaperForwardInt8", 2.0),
    # the training update no slower than PyTorch's (bench/torch_ddqn_update.py, same run)
    ("BM_TorchDdqnUpdateCompactBatch64", "BM_DdqnUpdateCompactBatch64", 1.0),
    # compact batch-1 forward at most 0.7 x OpenCV dnn
    ("BM_OpenCvCompactForward", "BM_CompactForwardFp32", 1.0 / 0.7),
    # batch-64 throughput at least 2 x the batch-1 loop's, per sample (both run 64 samples)
    ("BM_CompactForwardBatch1Loop64", "BM_CompactForwardBatch64", 2.0),
    ("BM_PaperForwardBatch1Loop64/iterations:1", "BM_PaperForwardBatch64/iterations:1", 2.0),
]
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def main(folder):
    medians = {}
    cpu = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        with open(path) as handle:
            report = json.load(handle)
        for row in report["benchmarks"]:
            if row.get("aggregate_name") != "median":
                continue
            medians[row["run_name"]] = row["real_time"] * TO_MS[row["time_unit"]]
            cpu[row["run_name"]] = row["cpu_time"] * TO_MS[row["time_unit"]]
    print("%-44s %12s %12s %10s %s" % ("benchmark", "median ms", "median CPU", "target", ""))
    missed = 0
    for name, ms in medians.items():
        target = TARGETS.get(name)
        verdict = ""
        if target is not None:
            verdict = "ok" if ms <= target else "MISSED"
            missed += verdict == "MISSED"
        cpu_target = CPU_TARGETS.get(name)
        if cpu_target is not None:
            verdict = "ok" if cpu[name] <= cpu_target else "MISSED"
            missed += verdict == "MISSED"
        print("%-44s %12.4f %12.4f %10s %s" % (name, ms, cpu[name],
                                                "" if target is None and cpu_target is None
                                                else ("<= %g" % target if target is not None
                                                      else "CPU <= %g" % cpu_target),
                                                verdict))
    for reference, ours, factor in RATIOS:
        if reference in medians and ours in medians:
            ratio = medians[reference] / medians[ours]
            verdict = "ok" if ratio >= factor else "MISSED"
            missed += verdict == "MISSED"
            print("%-44s %12.2f %12.2f %10s %s" % ("%s / %s" % (reference[3:], ours[3:]), ratio,
                                                    cpu[reference] / cpu[ours], ">= %g" % factor,
                                                    verdict))
    print("bench: %d targets missed" % missed)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
