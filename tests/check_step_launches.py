#!/usr/bin/env python3
"""Every kernel of the step launches through tlsph::stepFor / tlsph::stepReduce.

Those (include/tlsph/step/StepLaunch.hpp) ask Kokkos for the light-weight launch and check at
compile time that the functor fits a CUDA kernel argument: a plain Kokkos::parallel_for of a
functor of 512 B or more goes through CUDA constant memory, with a host wait at each launch. The
kinematics-stress and force-kick functors are 550 to 810 B. Prints each plain launch in the step's
files with its file and line, and exits 1 if there is one.

    python3 tests/check_step_launches.py SOURCE_DIR
"""
import pathlib
import re
import sys


def main(root):
    root = pathlib.Path(root)
    files = [root / "include/tlsph/impl/SolverStep_impl.hpp"]
    files += sorted(p for p in (root / "include/tlsph/step").glob("*.hpp") if p.name != "StepLaunch.hpp")
    bad = []
    for path in files:
        text = path.read_text()
        for m in re.finditer(r"Kokkos::parallel_(for|reduce|scan)\s*\(", text):
            line = text.count("\n", 0, m.start()) + 1
            bad.append(f"{path.relative_to(root)}:{line}: Kokkos::parallel_{m.group(1)} in the step "
                       "(launch it with tlsph::stepFor / stepReduce, include/tlsph/step/StepLaunch.hpp)")
    for b in bad:
        print(b)
    print(f"{len(files)} files of the step, {len(bad)} plain launches")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
