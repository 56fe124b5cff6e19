test_support = static_library('test_support', files('support/quadrature.cpp', 'support/doctest_main.cpp'),
  include_directories : [inc, include_directories('.')],
  dependencies : [punchline_dep, gsl])

unit_tests = {
  'special' : files('special/test_hyp2f1.cpp', 'special/test_cauchy.cpp'),
  'derive_edge_aligned' : files('derive/test_edge_aligned.cpp'),
  'derive_composition' : files('derive/test_composition.cpp'),
  'derive_power_appendix' : files('derive/test_power_appendix.cpp'),
  'derive_readable' : files('derive/test_readable.cpp'),
  'derive_formula' : files('derive/test_formula.cpp'),
  'language' : files('language/test_profile_parser.cpp'),
  'backend_exact' : files('backend/test_exact_precision.cpp', 'backend/test_grid.cpp'),
  'output' : files('output/test_number_format.cpp'),
  'mechanics' : files('mechanics/test_mechanics.cpp', 'mechanics/test_admissibility.cpp'),
  'history' : files('mechanics/test_history.cpp'),
  'codegen' : files('codegen/test_compiled.cpp', 'codegen/test_export.cpp', 'codegen/test_blocks.cpp'),
  'codegen_formula' : files('codegen/test_compiled_formula.cpp'),
  'quadrature' : files('codegen/test_quadrature_backend.cpp'),
  'panels' : files('codegen/test_panels.cpp'),
  'march' : files('codegen/test_march.cpp'),
}

source_dir_arg = ['-DPUNCHLINE_SOURCE_DIR="' + meson.project_source_root() + '"',
                  '-DPUNCHLINE_EXE="' + punchline_exe.full_path() + '"']

foreach name, sources : unit_tests
  exe = executable('test_' + name, sources,
    include_directories : include_directories('.'),
    cpp_args : source_dir_arg,
    link_with : test_support,
    dependencies : [punchline_dep, gsl, json])
  # codegen compiles run-time kernels for dozens of profiles (about 8 minutes on a quiet 2-core machine)
  test(name, exe, timeout : name == 'codegen' ? 1800 : 900, depends : punchline_exe,
    env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])
endforeach

# the complex SIMD lanes against std::complex, for the baseline lanes and (on x86-64) each SIMD set's,
# run where the processor has the set (support/run_if_cpu.py)
python3 = find_program('python3')
test('lanes', executable('test_lanes', files('codegen/test_lanes.cpp'), dependencies : xsimd))
if host_machine.cpu_family() == 'x86_64'
  foreach isa : simd_isas
    lane_exe = executable('test_lanes_' + isa[0], files('codegen/test_lanes.cpp'), dependencies : xsimd,
      cpp_args : isa[1] + ['-Wno-maybe-uninitialized', '-Wno-uninitialized'])
    test('lanes_' + isa[0], python3, args : [files('support/run_if_cpu.py'), ','.join(isa[1]), lane_exe])
  endforeach
endif

# every citation of docs/theory.md names a section it has
test('docs_citations', python3, args : [files('docs/check_citations.py'), meson.project_source_root()])
# lines <= 120 characters everywhere, C++ formatted by .clang-format (tools/format.sh)
test('style', python3, args : [files('docs/check_style.py'), meson.project_source_root()])
# every source compiles with clang++ too (the fuzz and sanitizer builds' compiler): -fsyntax-only
test('clang', python3, args : [files('build/check_clang.py'), meson.project_build_root(),
                               meson.project_source_root()], timeout : 600)

test('cli', python3, args : [files('cli/test_cli.py'), punchline_exe, meson.project_source_root()], timeout : 900,
  env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# reference tables: every value against eval --backend exact with 20 more digits; errors; output safety
test('table', python3, args : [files('cli/test_table.py'), punchline_exe, meson.project_source_root()],
  timeout : 900, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# parameter studies: each point against the scene run alone, the optimisers against dense grids
# (with MPI: the same study under mpirun -np 2, byte for byte)
test('sweep', python3, args : [files('cli/test_sweep.py'), punchline_exe, meson.project_source_root(),
                               mpi.found() ? 'mpi' : 'no-mpi'],
  timeout : 900, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# every -o keeps what punchline did not write; outputs appear whole or not at all
# punchline-benchmark's errors: missing inputs, bad POINTS, unknown arguments
test('benchmark_cli', python3, args : [files('cli/test_benchmark_cli.py'), benchmark_exe, meson.project_source_root()])

test('outputs', python3, args : [files('cli/test_outputs.py'), punchline_exe, meson.project_source_root()],
  timeout : 600, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# exported C++ and Python against the engine; the Python module needs NumPy, scipy and mpmath (on
# Debian: python3-numpy python3-scipy python3-mpmath for the system interpreter)
pymod = import('python')
numeric_modules = ['numpy', 'scipy', 'mpmath']
py_numeric = pymod.find_installation('python3', modules : numeric_modules, required : false)
if not py_numeric.found()
  py_numeric = pymod.find_installation('/usr/bin/python3', modules : numeric_modules)
endif
# load histories of [[step]] entries: Mindlin-Deresiewicz in closed form, the memory's pressures, both
# backends, the energy per cycle (traction times slip, the loop's area), refused histories
test('history_cli', py_numeric, args : [files('cli/test_history.py'), punchline_exe, meson.project_source_root()],
  timeout : 900, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])
# the paper's punch through [[step]] histories on 30 digits and compiled, against a reference by quadrature in
# mpmath that never runs punchline (support/paper_punch_reference.py); about 30 s
test('history_exact', py_numeric,
  args : [files('cli/test_history_exact.py'), punchline_exe, meson.project_source_root()],
  timeout : 300, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])
# load histories against an independent boundary-element solver (tests/support/bem_friction.py)
test('history_bem', py_numeric, args : [files('cli/test_history_bem.py'), punchline_exe, meson.project_source_root()],
  timeout : 300, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])
test('export_code', py_numeric,
  args : [files('codegen/test_export_code.py'), punchline_exe, meson.project_source_root()],
  timeout : 900, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# scenes' [[plot]] figures: PNGs of their size with their curves or maps, scripts and data beside them;
# the pixels are read with PIL (Debian python3-pil)
py_pil = pymod.find_installation('python3', modules : ['PIL'], required : false)
if not py_pil.found()
  py_pil = pymod.find_installation('/usr/bin/python3', modules : ['PIL'])
endif
test('plots', py_pil, args : [files('output/test_plots.py'), punchline_exe, meson.project_source_root()],
  timeout : 600, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# grid outputs as VTK XML, read back by VTK's own reader (Debian python3-vtk9)
py_vtk = pymod.find_installation('python3', modules : ['vtk', 'numpy'], required : false)
if not py_vtk.found()
  py_vtk = pymod.find_installation('/usr/bin/python3', modules : ['vtk', 'numpy'])
endif
test('vtk', py_vtk, args : [files('output/test_vtk.py'), punchline_exe, meson.project_source_root()],
  timeout : 900, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# the commands README.md and docs/examples/README.md show run as shown; README's Python example works
test('docs_examples', py_numeric,
  args : [files('docs/check_examples.py'), punchline_exe, meson.project_source_root()],
  timeout : 600, env : ['PUNCHLINE_CACHE=' + meson.current_build_dir() / 'kernel-cache'])

# the kernel cache loads only the user's own code: planted libraries in folders another user could
# write are refused and never run; damaged libraries are rebuilt, dead builds' folders removed
test('kernel_cache', python3, args : [files('codegen/test_kernel_cache.py'), punchline_exe,
  meson.project_source_root()], timeout : 600, is_parallel : false)

# generated text is reproducible: the same kernels, exports and derivations from every run
test('reproducible_text', python3, args : [files('codegen/test_reproducible.py'), generator_exe, punchline_exe,
  meson.project_source_root()], timeout : 600)

# fuzz targets (tests/fuzz/): every build replays the seed corpus and every input that once was a
# finding; tools/fuzz.sh builds them with libFuzzer (-Dfuzzing=true, clang) and runs them
fuzz_targets = ['expression', 'profile', 'scene']
foreach name : fuzz_targets
  replay = executable('replay_' + name, files('fuzz/fuzz_' + name + '.cpp', 'fuzz/replay_main.cpp'),
    include_directories : [inc, include_directories('.')],
    cpp_args : source_dir_arg,
    link_with : punchline_core,
    dependencies : punchline_deps)
  inputs = [meson.current_source_dir() / 'fuzz' / 'regressions' / name]
  if name != 'expression'
    inputs += [meson.project_source_root() / 'profiles']
  endif
  test('fuzz_regressions_' + name, replay, args : inputs, timeout : 300)
  if get_option('fuzzing')
    executable('fuzz_' + name, files('fuzz/fuzz_' + name + '.cpp'),
      include_directories : [inc, include_directories('.')],
      cpp_args : source_dir_arg,
      link_args : ['-fsanitize=fuzzer'],
      link_with : punchline_core,
      dependencies : punchline_deps)
  endif
endforeach

# `import punchline` from the build folder (python/), on the interpreter it was built for
test('python', python_module_py, args : [files('python/test_module.py'), punchline_exe, meson.project_source_root()],
  env : {'PYTHONPATH' : meson.project_build_root() / 'python',
         'PUNCHLINE_CACHE' : meson.current_build_dir() / 'kernel-cache'},
  timeout : 900)

# the installed library, pkg-config file and headers, used by a project outside the tree
test('install', python3, args : [files('install/test_install.py'), meson.project_build_root(),
                                 meson.project_source_root(), punchline_exe, python_module_py.full_path()],
  timeout : 600, is_parallel : false)
