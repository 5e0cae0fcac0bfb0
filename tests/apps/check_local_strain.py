#!/usr/bin/python3
"""Checks dem_local_strain's summary of a run that has not localized: the neighbourhoods' mean
displacement gradient is the walls' strain to TOLERANCE (relative), a homogeneous deformation
seen from inside (the interior neighbourhoods of a small specimen, fluctuations included).

Usage: check_local_strain.py OUTPUT TOLERANCE   (OUTPUT: the app's printed summary)
"""

import re
import sys


def main(path, tolerance):
    text = open(path).read()
    walls = re.search(r"eps22 (\S+) %, eps11 (\S+) % \(walls\)", text)
    mean = re.search(r"mean over them: H11 (\S+) %, H22 (\S+) %", text)
    if not walls or not mean:
        sys.exit(f"{path}: no summary lines in\n{text}")
    e22, e11 = float(walls.group(1)), float(walls.group(2))
    h11, h22 = float(mean.group(1)), float(mean.group(2))
    failures = []
    for name, h, e in (("H11", h11, e11), ("H22", h22, e22)):
        if e == 0 or abs(h / e - 1) > tolerance:
            failures.append(f"mean {name} = {h} % against the walls' {e} %")
    for f in failures:
        print("FAIL:", f)
    print(f"walls eps11 {e11} %, eps22 {e22} %; neighbourhoods H11 {h11} %, H22 {h22} %")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], float(sys.argv[2])))
