project('sph2d', 'c', 'fortran',
  version: '0.1.0',
  meson_version: '>=1.1',
  default_options: ['buildtype=release', 'warning_level=1', 'b_ndebug=if-release', 'b_lto=true'])

fc = meson.get_compiler('fortran')
py = import('python').find_installation(pure: false)
py_dep = py.dependency()
omp = dependency('openmp', language: 'fortran', required: get_option('openmp'))

# -fno-semantic-interposition: the core is linked into a shared object (the f2py extension) as
# well as the executable; in a shared object gcc otherwise assumes any exported procedure may
# be replaced at load time and will not inline it across modules (the kernel into the pair
# loops), which made the extension's runs 1.6-1.8x slower than the executable's (2026-12-22,
# docs/performance.md); the answers are bit for bit the same either way
fflags = ['-Wno-compare-reals', '-Wno-maybe-uninitialized', '-fno-semantic-interposition']
if get_option('native')
  fflags += ['-march=native']
endif
if get_option('debug_checks')
  fflags += ['-fcheck=all', '-ffpe-trap=invalid,zero,overflow', '-finit-real=snan', '-g']
endif
add_project_arguments(fc.get_supported_arguments(fflags), language: 'fortran')

# version string: project version + git description, baked into meta.json
version_in = configure_file(input: 'fortran/system/sph_build_info.f90.in', output: 'sph_build_info.f90.in',
  configuration: {'VERSION': meson.project_version(), 'VCS_TAG': '@VCS_TAG@'})
build_info = vcs_tag(input: version_in, output: 'sph_build_info.f90',
  command: ['git', '-C', meson.project_source_root(), 'describe', '--always', '--dirty'],
  fallback: 'unknown')

# the modules the force loops use, then the force loops for x86-64-v3 (AVX2,
# FMA) on x86-64, chosen at run time (fortran/physics/sph_forces.F90), then the rest
base_src = files(
  'fortran/system/sph_kinds.f90',
  'fortran/physics/sph_kernels.f90',
  'fortran/physics/sph_eos.f90',
  'fortran/neighbours/sph_neighbours.f90',
  'fortran/state/sph_config.f90',
  'fortran/physics/sph_pair_options.f90',
  'fortran/state/sph_state.f90',
)
base = static_library('sph2d_base', base_src, dependencies: omp, pic: true)
core_libs = [base]
core_fargs = []
if host_machine.cpu_family() == 'x86_64' and fc.has_argument('-march=x86-64-v3') and not get_option('native')
  core_libs += static_library('sph2d_forces_v3', 'fortran/physics/sph_forces_v3.f90', link_with: base,
    fortran_args: ['-march=x86-64-v3'], dependencies: omp, pic: true)
  core_fargs += ['-DSPH_HAVE_V3']
endif

core_src = files(
  'fortran/io/sph_keys.f90',
  'fortran/io/sph_nml_check.f90',
  'fortran/io/sph_namelist.f90',
  'fortran/scene/sph_setup.f90',
  'fortran/system/sph_sys.f90',
  'fortran/time/sph_diagnostics.f90',
  'fortran/physics/sph_forces_base.f90',
  'fortran/physics/sph_forces.F90',
  'fortran/system/sph_cpu.c',
  'fortran/time/sph_integrator.f90',
  'fortran/io/sph_output.f90',
  'fortran/system/sph_signals.f90',
  'fortran/io/sph_checkpoint.f90',
  'fortran/time/sph_solver.f90',
)
core = static_library('sph2d_core', [core_src, build_info], link_with: core_libs, fortran_args: core_fargs,
  dependencies: omp, pic: true)

executable('sph2d', 'app/sph2d.f90', link_with: core, dependencies: omp, install: true)

# f2py extension: one thin interface file (fortran/f2py/sph2d_api.f90)
incdir_numpy = run_command(py, ['-c', 'import numpy; print(numpy.get_include())'], check: true).stdout().strip()
incdir_f2py = run_command(py, ['-c', 'import numpy.f2py; print(numpy.f2py.get_include())'], check: true).stdout().strip()
api_src = files('fortran/f2py/sph2d_api.f90')
api_c = custom_target('_sph2dmodule',
  input: api_src,
  output: ['_sph2dmodule.c', '_sph2d-f2pywrappers.f'],
  command: [py, '-m', 'numpy.f2py', '@INPUT@', '-m', '_sph2d', '--lower', '--build-dir', '@OUTDIR@'])
py.extension_module('_sph2d',
  [api_src, api_c, incdir_f2py / 'fortranobject.c'],
  include_directories: include_directories(incdir_numpy, incdir_f2py),
  link_with: core,
  dependencies: [py_dep, omp],
  install: true,
  subdir: 'pysph_wrap')

py.install_sources(
  'pysph_wrap/__init__.py',
  'pysph_wrap/errors.py',
  'pysph_wrap/__main__.py',
  'pysph_wrap/case.py',
  'pysph_wrap/keys.py',
  'pysph_wrap/runner.py',
  'pysph_wrap/io.py',
  'pysph_wrap/analysis.py',
  'pysph_wrap/plots.py',
  'pysph_wrap/cli.py',
  'pysph_wrap/reference.py',
  'pysph_wrap/study.py',
  'pysph_wrap/sweep.py',
  'pysph_wrap/xdmf.py',
  subdir: 'pysph_wrap')
