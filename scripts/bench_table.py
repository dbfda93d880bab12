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
]
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def main(folder):
    medians = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        with open(path) as handle:
            report = json.load(handle)
        for row in report["benchmarks"]:
            if row.get("aggregate_name") != "median":
                continue
            medians[row["run_name"]] = row["real_time"] * TO_MS[row["time_unit"]]
    print("%-44s %12s %10s %s" % ("benchmark", "median ms", "target", ""))
    missed = 0
    for name, ms in medians.items():
        target = TARGETS.get(name)
        verdict = ""
        if target is not None:
            verdict = "ok" if ms <= target else "MISSED"
            missed += verdict == "MISSED"
        print("%-44s %12.4f %10s %s" % (name, ms, "" if target is None else "<= %g" % target,
                                         verdict))
    for reference, ours, factor in RATIOS:
        if reference in medians and ours in medians:
            ratio = medians[reference] / medians[ours]
            verdict = "ok" if ratio >= factor else "MISSED"
            missed += verdict == "MISSED"
            print("%-44s %12.1f %10s %s" % ("%s / %s" % (reference[3:], ours[3:]), ratio,
                                             ">= %g" % factor, verdict))
    print("bench: %d targets missed" % missed)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
