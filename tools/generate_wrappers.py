"""Run f90wrap or f2py-f90wrap inside meson's output directory.

Both generators write into the current directory and have no output-directory option, so
meson calls this helper with its own interpreter:

    python generate_wrappers.py f90wrap OUTDIR KIND_MAP SOURCE...
    python generate_wrappers.py f2py OUTDIR KIND_MAP WRAPPER...
"""

import os
import sys


def main(argv):
    tool, outdir, kind_map, *sources = argv
    kind_map = os.path.abspath(kind_map)
    sources = [os.path.abspath(s) for s in sources]
    os.makedirs(outdir, exist_ok=True)
    os.chdir(outdir)
    if tool == "f90wrap":
        from f90wrap.scripts import main as f90wrap_main

        sys.argv = ["f90wrap", "-m", "_wrapped", "--f90-mod-name", "fuelplan._core",
                    "-k", kind_map, *sources]
        return f90wrap_main.main() or 0
    if tool == "f2py":
        from f90wrap.scripts import f2py_f90wrap

        sys.argv = ["f2py-f90wrap", "-m", "_core", "--lower", "--f2cmap", kind_map, *sources]
        try:
            f2py_f90wrap.main()
        except SystemExit as exc:  # numpy.f2py ends with sys.exit on some paths
            return exc.code or 0
        return 0
    raise SystemExit(f"unknown tool {tool!r}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
