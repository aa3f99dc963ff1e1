#!/usr/bin/env python3
"""Reads a Bathyray dataset's COCO file with NumPy alone: decodes every annotation's
uncompressed RLE mask and checks it against its box and area, then prints per-class
counts (no pycocotools needed).

    PYTHONPATH=build/python python3 python/examples/coco_reader.py DATASET_DIR [--sensor side_scan]

DATASET_DIR is the --out of `dynamics_client dataset` (docs/datasets.md).
"""

import argparse
import collections
import json
import os

import numpy as np


def decode_rle(segmentation):
    """Binary mask (height, width) of COCO's uncompressed RLE: run lengths over the
    column-major flattening, alternating zeros and ones, starting with zeros."""
    height, width = segmentation["size"]
    flat = np.zeros(height * width, dtype=np.uint8)
    position, value = 0, 0
    for run in segmentation["counts"]:
        if value:
            flat[position:position + run] = 1
        position += run
        value ^= 1
    return flat.reshape((width, height)).T


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("--sensor", default="side_scan", choices=("side_scan", "camera"))
    args = parser.parse_args()
    with open(os.path.join(args.dataset, "annotations", f"{args.sensor}.json"), encoding="utf-8") as f:
        coco = json.load(f)
    names = {c["id"]: c["name"] for c in coco["categories"]}
    counts = collections.Counter()
    for annotation in coco["annotations"]:
        mask = decode_rle(annotation["segmentation"])
        rows, cols = np.nonzero(mask)
        x, y, w, h = annotation["bbox"]
        assert mask.sum() == annotation["area"], annotation["id"]
        assert (cols.min(), rows.min(), cols.max() - cols.min() + 1,
                rows.max() - rows.min() + 1) == (x, y, w, h), annotation["id"]
        counts[names[annotation["category_id"]]] += 1
    print(f"{len(coco['images'])} images, {len(coco['annotations'])} annotations "
          "(every mask matches its box and area)")
    for name, count in sorted(counts.items()):
        print(f"  {name:12s} {count}")


if __name__ == "__main__":
    main()
