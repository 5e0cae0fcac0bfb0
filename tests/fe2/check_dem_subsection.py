#!/usr/bin/env python3
"""The DEM subsection of an FE2 input describes the same specimen as a dem_biaxial input.

FE2 reads the consolidated specimen of the pure-DEM run only if the two parameter sets have the
same fingerprint (docs/fe2.md, "What it does"); otherwise it refuses the run's snapshot. Every
entry of the two, the built-in defaults of dem_biaxial included, must agree (numbers as
numbers), except the thread count, which does not change the results.

Usage: check_dem_subsection.py <dem_biaxial> <dem_biaxial.prm> <fe2_biaxial.prm>
"""
import subprocess
import sys

IGNORED = {"Numerics/Threads"}


def entries(lines, prefix=()):
    """Subsection path -> value of every 'set' line (comments stripped)."""
    out, stack = {}, list(prefix)
    for raw in lines:
        line = raw.split("#")[0].strip()
        if line.startswith("subsection "):
            stack.append(line[len("subsection "):].strip())
        elif line == "end":
            stack.pop()
        elif line.startswith("set "):
            key, value = line[4:].split("=", 1)
            out["/".join(stack + [key.strip()])] = value.strip()
    return out


def same(a, b):
    try:
        return float(a) == float(b)
    except ValueError:
        return a == b


def main():
    app, dem_prm, fe2_prm = sys.argv[1:4]
    printed = subprocess.run([app, "--print-parameters"], check=True, capture_output=True,
                             text=True).stdout.splitlines()
    defaults = entries(printed)
    dem = dict(defaults, **entries(open(dem_prm)))
    fe2_all = entries(open(fe2_prm))
    fe2 = dict(defaults, **{k[len("DEM/"):]: v for k, v in fe2_all.items()
                            if k.startswith("DEM/")})
    differ = [f"DEM/{k}: {fe2.get(k)} in {fe2_prm}, {dem.get(k)} in {dem_prm}"
              for k in sorted(set(dem) | set(fe2))
              if k not in IGNORED and not same(dem.get(k), fe2.get(k))]
    if differ:
        print("the FE2 input's DEM subsection differs from the DEM input:\n  " +
              "\n  ".join(differ))
        return 1
    print(f"{len(dem)} DEM entries agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
