project('punchline', 'cpp',
  version : '0.1.0',
  license : 'GPL-2.0-or-later',
  meson_version : '>=1.0',
  default_options : ['cpp_std=c++17', 'warning_level=2', 'buildtype=debugoptimized'])

cxx = meson.get_compiler('cpp')
add_project_arguments('-DPUNCHLINE_VERSION="' + meson.project_version() + '"', language : 'cpp')
# the kernel generator, run by the kernel cache (next to libpunchline in a build tree)
# The SIMD instruction sets beyond the baseline, widest first: libpunchline loads the built-in kernels
# of the widest one this processor has from its module (punchline-kernels-NAME, below), and the
# run-time kernels are compiled with its flags (simd_flags() in kernel_library.cpp reads this list).
simd_isas = [
  ['avx512', ['-mavx512f', '-mavx512dq', '-mavx512cd', '-mavx512bw', '-mavx512vl', '-mavx2', '-mfma']],
  ['avx2', ['-mavx2', '-mfma']],
]
simd_isas_text = []
foreach isa : simd_isas
  simd_isas_text += isa[0] + ':' + ','.join(isa[1])
endforeach
add_project_arguments('-DPUNCHLINE_SIMD_ISAS="' + ';'.join(simd_isas_text) + '"', language : 'cpp')
add_project_arguments('-DPUNCHLINE_INSTALLED_GENERATOR="' +
                      (get_option('prefix') / get_option('libexecdir') / 'punchline-generate') + '"', language : 'cpp')

ginac = dependency('ginac')
cln = dependency('cln')
gsl = dependency('gsl')
cli11 = dependency('CLI11')
eigen = dependency('eigen3')
threads = dependency('threads')
tomlpp = dependency('tomlplusplus')
json = dependency('nlohmann_json')
# the block kernels' SIMD lanes (runtime/simd_double.hpp, header-only; the run-time kernels find
# it on the compiler's default path)
xsimd = dependency('xsimd', version : '>=8')
flint = cxx.find_library('flint')
arb = cxx.find_library('flint-arb')
gmp = dependency('gmp', required : false)
if not gmp.found()
  gmp = cxx.find_library('gmp')
endif
if not cxx.has_header('doctest/doctest.h')
  error('doctest not found: run tools/install-deps.sh')
endif

inc = include_directories('include')

libpunchline_sources = files(
  'src/special/arb_bridge.cpp',
  'src/special/hyp2f1.cpp',
  'src/special/cauchy.cpp',
  'src/special/gamma.cpp',
  'src/special/tanh_sinh.cpp',
  'src/special/slope_integral.cpp',
  'src/language/primitives.cpp',
  'src/language/expression_reader.cpp',
  'src/language/profile_parser.cpp',
  'src/derive/master_integrals.cpp',
  'src/derive/closed_forms.cpp',
  'src/derive/decompose.cpp',
  'src/derive/derivation.cpp',
  'src/derive/readable.cpp',
  'src/backend/exact_backend.cpp',
  'src/mechanics/stresses.cpp',
  'src/mechanics/exact_mechanics.cpp',
  'src/mechanics/material.cpp',
  'src/mechanics/admissibility.cpp',
  'src/mechanics/fields.cpp',
  'src/output/number_format.cpp',
  'src/output/output.cpp',
  'src/output/plot.cpp',
  'src/output/vtk.cpp',
  'src/output/messages.cpp',
  'src/codegen/runtime.cpp',
  'src/codegen/expression_printer.cpp',
  'src/codegen/kernel_generator.cpp',
  'src/codegen/code_export.cpp',
  'src/codegen/latex_export.cpp',
  'src/codegen/closed_form_export.cpp',
  'src/codegen/builtin_kernels.cpp',
  'src/codegen/kernel_request.cpp',
  'src/codegen/kernel_library.cpp',
  'src/codegen/kernel_cache.cpp',
  'src/codegen/text_request.cpp',
  'src/codegen/stable_term_order.cpp',
  'src/backend/compiled_backend.cpp',
  'src/backend/compiled_history.cpp',
  'src/backend/grid.cpp',
  'src/backend/evaluation.cpp',
  'src/scene/scene_reader.cpp',
  'src/scene/reference_table.cpp',
  'src/scene/scene_runner.cpp',
  'src/scene/sweep.cpp',
  'src/scene/sweep_output.cpp',
)

# the runtime's text, pasted into exported code (export --to cpp|python)
runtime_dir = 'src/codegen/runtime/'
embedded_runtime = custom_target('embedded_runtime',
  output : 'embedded_runtime.cpp',
  input : files('tools/embed_text.py', runtime_dir + 'cauchy_double.hpp', runtime_dir + 'hyp2f1_arb.hpp',
                runtime_dir + 'cauchy_numpy.py', runtime_dir + 'limit_root.hpp', runtime_dir + 'limit_root.py',
                runtime_dir + 'gauss_legendre.hpp', runtime_dir + 'growth_double.hpp', runtime_dir + 'growth_numpy.py',
                runtime_dir + 'simd_double.hpp', runtime_dir + 'routes_double.hpp', runtime_dir + 'stresses.hpp',
                runtime_dir + 'stresses_numpy.py', runtime_dir + 'mechanics_double.hpp',
                runtime_dir + 'mechanics_numpy.py', runtime_dir + 'slope_double.hpp', runtime_dir + 'coulomb.hpp',
                runtime_dir + 'cauchy.hpp', runtime_dir + 'panels_double.hpp',
                runtime_dir + 'march.hpp', runtime_dir + 'coulomb_numpy.py'),
  command : [find_program('python3'), '@INPUT0@', '@OUTPUT@', 'cauchy_double_text=@INPUT17@+@INPUT1@',
             'hyp2f1_arb_text=@INPUT2@', 'cauchy_numpy_text=@INPUT3@', 'limit_root_text=@INPUT4@',
             'limit_root_py_text=@INPUT5@', 'gauss_legendre_text=@INPUT6@', 'growth_double_text=@INPUT7@',
             'growth_numpy_text=@INPUT8@', 'simd_double_text=@INPUT9@', 'routes_double_text=@INPUT10@',
             'stresses_text=@INPUT11@', 'stresses_numpy_text=@INPUT12@',
             'mechanics_double_text=@INPUT18@+@INPUT19@+@INPUT13@',
             'mechanics_numpy_text=@INPUT14@', 'slope_double_text=@INPUT15@', 'coulomb_text=@INPUT16@',
             'coulomb_numpy_text=@INPUT20@'])

dl = cxx.find_library('dl', required : false)
punchline_deps = [ginac, cln, arb, flint, gmp, tomlpp, json, dl, eigen, threads, xsimd, gsl]

# Everything but the shipped profiles' built-in kernels: the generator links it to produce them.
punchline_core = static_library('punchline_core', libpunchline_sources, embedded_runtime,
  include_directories : [inc, include_directories('src/codegen')],
  dependencies : punchline_deps,
  pic : true)

generator_exe = executable('punchline-generate', files('tools/generate_kernels.cpp'),
  include_directories : inc,
  link_with : punchline_core,
  dependencies : punchline_deps,
  install : true,
  install_dir : get_option('libexecdir'))

# Built-in kernels of the shipped profiles (every field), generated at build time and compiled
# into the library; `--backend compiled` finds them by profile text and needs no compiler then.
shipped_kernel_profiles = ['hertz_edge', 'rounded', 'rounded_wedge', 'power', 'sympower', 'flat_rounded',
                           'flat_rounded_asym']
builtin_kernel_sources = []
foreach name : shipped_kernel_profiles
  builtin_kernel_sources += custom_target('kernels_' + name,
    input : files('profiles' / name + '.prof'),
    output : 'builtin_kernels_' + name + '.cpp',
    command : [generator_exe, '@INPUT@', '@OUTPUT@'])
endforeach

# kernel_flags: also the run-time kernels' (src/codegen/kernel_library.cpp)
libpunchline = library('punchline', builtin_kernel_sources,
  include_directories : [inc, include_directories('src/codegen')],
  cpp_args : ['-fcx-fortran-rules'],
  link_whole : punchline_core,
  dependencies : punchline_deps,
  install : true)

# The same kernels for each SIMD set (AVX-512: 8 lanes, AVX2: 4), modules libpunchline loads on
# processors that have them (builtin_kernels.cpp).
if host_machine.cpu_family() == 'x86_64'
  foreach isa : simd_isas
    shared_module('punchline-kernels-' + isa[0], builtin_kernel_sources,
      name_prefix : '',
      include_directories : [inc, include_directories('src/codegen')],
      # (GCC 12's own AVX-512 intrinsics warn of their deliberately undefined registers)
      cpp_args : ['-fcx-fortran-rules'] + isa[1] + ['-Wno-maybe-uninitialized', '-Wno-uninitialized'],
      # its copies of the runtime's inline functions are SIMD code: hidden, so that the module
      # calls its own and neither it nor libpunchline binds to the other's
      gnu_symbol_visibility : 'hidden',
      link_with : libpunchline,
      dependencies : punchline_deps,
      install : true,
      install_dir : get_option('libdir') / 'punchline')
  endforeach
endif

# The installed C++ API: these headers (README's "Use from C++" says which are meant for users), the
# library, and punchline.pc for another project's dependency('punchline').
install_headers(files('include/punchline/admissibility.hpp', 'include/punchline/codegen.hpp',
                      'include/punchline/compiled_backend.hpp', 'include/punchline/derivation.hpp',
                      'include/punchline/errors.hpp', 'include/punchline/evaluation.hpp',
                      'include/punchline/exact_backend.hpp',
                      'include/punchline/fields.hpp', 'include/punchline/friction.hpp',
                      'include/punchline/grid.hpp', 'include/punchline/load_history.hpp',
                      'include/punchline/material.hpp', 'include/punchline/mechanics.hpp',
                      'include/punchline/number_format.hpp', 'include/punchline/output.hpp',
                      'include/punchline/plot.hpp', 'include/punchline/primitives.hpp',
                      'include/punchline/profile.hpp', 'include/punchline/scene.hpp',
                      'include/punchline/special.hpp', 'include/punchline/sweep.hpp',
                      'include/punchline/vtk.hpp'),
                subdir : 'punchline')
import('pkgconfig').generate(libpunchline,
  name : 'punchline',
  description : 'Exact solutions of plane elastic contact by superposition of flat punches',
  requires : [ginac, cln, eigen])

punchline_dep = declare_dependency(link_with : libpunchline,
  include_directories : inc,
  dependencies : [ginac, cln, eigen])

# MPI for `mpirun punchline sweep` only: the library and a run without mpirun do not use it
mpi = dependency('mpi', language : 'cpp', required : get_option('mpi'))
punchline_exe = executable('punchline',
  files('src/cli/main.cpp', 'src/cli/derive_command.cpp', 'src/cli/eval_command.cpp',
        'src/cli/run_command.cpp', 'src/cli/check_command.cpp', 'src/cli/export_command.cpp',
        'src/cli/plot_command.cpp', 'src/cli/table_command.cpp',
        'src/cli/sweep_command.cpp', 'src/cli/sweep_mpi.cpp'),
  cpp_args : mpi.found() ? ['-DPUNCHLINE_MPI', '-DOMPI_SKIP_MPICXX'] : [],  # the C API only
  dependencies : [punchline_dep, cli11, json, mpi],
  install : true)

benchmark_exe = executable('punchline-benchmark', files('tools/benchmark.cpp', 'tools/benchmark_trade.cpp',
                                                        'tools/benchmark_sweep.cpp'),
  include_directories : include_directories('src/codegen'),  # the runtime's constants (table_points)
  dependencies : [punchline_dep, threads, json, xsimd])
benchmark('kernels', benchmark_exe, args : [meson.project_source_root() / 'profiles'], timeout : 3600)
benchmark('sweep', benchmark_exe, args : ['--sweep', meson.project_source_root() / 'profiles'], timeout : 3600)
benchmark('trade', benchmark_exe, args : ['--trade', meson.current_build_dir() / 'trade',
                                          meson.project_source_root() / 'profiles'], timeout : 3600)

subdir('python')
subdir('tests')
