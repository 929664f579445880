project('fuelplan', ['c', 'fortran'],
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.1',
  default_options: ['buildtype=release', 'warning_level=1'],
)

py = import('python').find_installation(pure: false)
py_dep = py.dependency()
fc = meson.get_compiler('fortran')

incdir_numpy = run_command(py, ['-c', 'import numpy; print(numpy.get_include())'],
  check: true).stdout().strip()
incdir_f2py = run_command(py, ['-c', 'import numpy.f2py; print(numpy.f2py.get_include())'],
  check: true).stdout().strip()
np_inc = include_directories(incdir_numpy, incdir_f2py)

# The core never traps on floating-point exceptions (and gfortran's -ffpe-trap has no effect
# in an extension module): saying so lets the dynamic program's masked loops vectorise.
# -frecursive keeps every local array on the stack (never gfortran's implicit static storage),
# so that plans may run in several threads at once with the GIL released.
fortran_args = fc.get_supported_arguments('-fno-trapping-math', '-frecursive')
if get_option('buildtype') == 'debug'
  # -fcheck=all alone trips on the wrapper's recursion guard (build-facts.md)
  fortran_args += fc.get_supported_arguments('-fcheck=all,no-recursion', '-Wall', '-Wextra',
    '-fbacktrace', '-Wno-unused-dummy-argument')
endif

# The core, bottom to top: nothing lower uses anything higher.
core_sources = files(
  'fortran/kinds.f90',
  'fortran/linear_solve.f90',
  'fortran/status.f90',
  'fortran/aircraft.f90',
  'fortran/atmosphere.f90',
  'fortran/jet_model.f90',
  'fortran/fuel_burn.f90',
  'fortran/performance.f90',
  'fortran/turbojet_fit.f90',
  'fortran/energy_state.f90',
  'fortran/weather.f90',
  'fortran/physical.f90',
  'fortran/matrix.f90',
  'fortran/problem.f90',
  'fortran/dynamic_program.f90',
  'fortran/path.f90',
  'fortran/ridge.f90',
  'fortran/route_weather.f90',
  'fortran/restricted_move.f90',
  'fortran/flight.f90',
  'fortran/planner.f90',
  'fortran/procedures.f90',
  'fortran/api.f90',
)
# Only the facade is seen by f90wrap.
facade = files('fortran/api.f90')
kind_map = files('tools/kind_map')
generate = files('tools/generate_wrappers.py')

core_deps = []
if get_option('openmp')
  core_deps += dependency('openmp', language: 'fortran')
endif

core_lib = static_library('fuelplan_core', core_sources,
  fortran_args: fortran_args,
  dependencies: core_deps,
  pic: true,
)

wrapped = custom_target('f90wrap',
  input: [facade],
  output: ['f90wrap_api.f90', '_wrapped.py'],
  command: [py, generate, 'f90wrap', '@OUTDIR@', kind_map, '@INPUT@'],
  install: true,
  install_dir: [false, py.get_install_dir() / 'fuelplan'],
  install_tag: 'python-runtime',
)

f2py_out = custom_target('f2py',
  input: [wrapped[0]],
  output: ['_coremodule.c', '_core-f2pywrappers.f'],
  command: [py, generate, 'f2py', '@OUTDIR@', kind_map, '@INPUT@'],
)

py.extension_module('_core',
  [wrapped[0], f2py_out, incdir_f2py / 'fortranobject.c'],
  include_directories: np_inc,
  link_with: core_lib,
  fortran_args: fortran_args,
  dependencies: [py_dep] + core_deps,
  install: true,
  subdir: 'fuelplan',
)

py.install_sources(
  'python/fuelplan/__init__.py',
  'python/fuelplan/_data.py',
  'python/fuelplan/errors.py',
  'python/fuelplan/_extras.py',
  'python/fuelplan/validation.py',
  'python/fuelplan/aircraft.py',
  'python/fuelplan/fuel.py',
  'python/fuelplan/tables.py',
  'python/fuelplan/flight.py',
  'python/fuelplan/flightfile.py',
  'python/fuelplan/report.py',
  'python/fuelplan/apple2.py',
  'python/fuelplan/replay.py',
  'python/fuelplan/export.py',
  'python/fuelplan/plots.py',
  'python/fuelplan/section7.py',
  'python/fuelplan/winds.py',
  'python/fuelplan/logbook.py',
  'python/fuelplan/review.py',
  'python/fuelplan/adapt.py',
  'python/fuelplan/performance.py',
  'python/fuelplan/turbojet_fit.py',
  'python/fuelplan/compare_aircraft.py',
  'python/fuelplan/procedures.py',
  'python/fuelplan/route.py',
  'python/fuelplan/fuelpolicy.py',
  'python/fuelplan/routeplan.py',
  'python/fuelplan/navlog.py',
  'python/fuelplan/energy_state.py',
  'python/fuelplan/costindex.py',
  'python/fuelplan/batch.py',
  'python/fuelplan/cli.py',
  'python/fuelplan/__main__.py',
  subdir: 'fuelplan',
)
install_subdir('fixtures', install_dir: py.get_install_dir() / 'fuelplan' / 'data',
  strip_directory: true)
