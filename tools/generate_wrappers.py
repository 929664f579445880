"""Run f90wrap or f2py-f90wrap inside meson's output directory.

Both generators write into the current directory and have no output-directory option, so
meson calls this helper with its own interpreter:

    python generate_wrappers.py f90wrap OUTDIR KIND_MAP SOURCE...
    python generate_wrappers.py f2py OUTDIR KIND_MAP WRAPPER...

After f90wrap, every wrapper routine gets f2py's `threadsafe` directive, so that the call into
Fortran runs between Py_BEGIN_ALLOW_THREADS and Py_END_ALLOW_THREADS: the GIL is released for
the duration of a plan (docs/architecture.md, "The GIL"). That is safe because the facade
only reads and writes the numpy buffers f2py has already checked and made contiguous, and the
core keeps no state between calls (no SAVE, no module variables; -frecursive in meson.build).
"""

import os
import re
import sys

THREADSAFE = "    !f2py threadsafe\n"
#: f2py-f90wrap's Ctrl-C trap around each Fortran call (f90wrap/scripts/f2py_f90wrap.py).
SIGINT_SET = "_npy_sig_save = PyOS_setsig(SIGINT, f90wrap_abort_int_handler);"
SIGINT_RESTORE = "PyOS_setsig(SIGINT, _npy_sig_save);"


def mark_threadsafe(path):
    """Add `!f2py threadsafe` after the first `use` line of every wrapper subroutine."""
    with open(path) as f:
        lines = f.readlines()
    out, inside = [], False
    for line in lines:
        out.append(line)
        if re.match(r"\s*subroutine\s+f90wrap_", line, re.I):
            inside = True
        elif inside and re.match(r"\s*use\s+", line, re.I):
            out.append(THREADSAFE)
            inside = False
    with open(path, "w") as f:
        f.writelines(out)
    return sum(1 for line in out if line == THREADSAFE)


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
        rc = f90wrap_main.main() or 0
        if rc == 0:
            for name in os.listdir("."):
                if name.startswith("f90wrap_") and name.endswith(".f90"):
                    if mark_threadsafe(name) == 0:
                        raise SystemExit(f"{name}: no wrapper routine marked threadsafe")
        return rc
    if tool == "f2py":
        import numpy.f2py
        from f90wrap.scripts import f2py_f90wrap

        f2py_main = numpy.f2py.main

        def f2py_main_without_sigint_trap():
            # f2py-f90wrap has patched f2py's rules by now: drop the Ctrl-C trap it puts
            # around every Fortran call (a SIGINT handler that longjmps to one global jmp_buf).
            # With the GIL released the jump lands without the GIL, or in another thread's
            # call, and crashes (issue 15); Python's own handler then stays in place, and a long
            # plan is stopped through the core's control array instead (flight._solve).
            rules = numpy.f2py.rules.routine_rules
            rules["body"] = (rules["body"].replace(SIGINT_SET, "_npy_sig_save = NULL;")
                             .replace(SIGINT_RESTORE, "(void)_npy_sig_save;"))
            return f2py_main()

        numpy.f2py.main = f2py_main_without_sigint_trap
        sys.argv = ["f2py-f90wrap", "-m", "_core", "--lower", "--f2cmap", kind_map, *sources]
        try:
            f2py_f90wrap.main()
        except SystemExit as exc:  # numpy.f2py ends with sys.exit on some paths
            if exc.code:
                return exc.code
        finally:
            numpy.f2py.main = f2py_main
        with open("_coremodule.c") as fh:
            if SIGINT_SET in fh.read():
                raise SystemExit("_coremodule.c: the f2py-f90wrap SIGINT trap is still there")
        return 0
    raise SystemExit(f"unknown tool {tool!r}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
