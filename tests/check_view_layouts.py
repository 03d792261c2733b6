#!/usr/bin/env python3
"""Every Kokkos::View of rank 2 or more in tlsph's headers and sources names its layout.

A View that names none is LayoutRight on the host and LayoutLeft on a GPU, so code that passes the
host's tests can read a GPU's arrays in the wrong order (DenseRows.hpp indexes rows). Views
in HostSpace are exempt (LayoutRight in every build). Prints each offending declaration with its
file and line, and exits 1 if there is one.

    python3 tests/check_view_layouts.py SOURCE_DIR
"""
import pathlib
import re
import sys


def template_arguments(text, start):
    """The text between the '<' at text[start] and its matching '>'."""
    depth = 0
    for k in range(start, len(text)):
        if text[k] == "<":
            depth += 1
        elif text[k] == ">":
            depth -= 1
            if depth == 0:
                return text[start + 1:k]
    return text[start + 1:]


def main(root):
    bad = []
    files = sorted(pathlib.Path(root, "include").rglob("*.hpp")) + sorted(pathlib.Path(root, "src").rglob("*.[ch]pp"))
    for path in files:
        text = path.read_text()
        for m in re.finditer(r"Kokkos::View<", text):
            args = template_arguments(text, m.end() - 1)
            data_type = args.split(",")[0]
            if data_type.count("*") + data_type.count("[") < 2:
                continue  # rank 0 or 1: one layout
            if "Layout" in args or "HostSpace" in args:
                continue
            line = text.count("\n", 0, m.start()) + 1
            bad.append(f"{path.relative_to(root)}:{line}: Kokkos::View<{args}> names no layout")
    for b in bad:
        print(b)
    print(f"{len(files)} files, {len(bad)} Views of rank 2 or more without a layout "
          "(use Views<M>::Vector/Tensor for rows, NativeView<T, M> for the rest: include/tlsph/MemorySpaces.hpp)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
