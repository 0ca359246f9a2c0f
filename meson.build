project('ftanalyze', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized', 'b_lto=true'])

cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required : false)
# LAPACKE's headers only: src/linalg.c opens the library on first use
lapacke_dep = dependency('lapacke').partial_dependency(compile_args : true, includes : true)
dl_dep = cc.find_library('dl', required : false)
gsl_dep = dependency('gsl')
omp_dep = dependency('openmp', required : false)
thread_dep = dependency('threads')
deps = [lapacke_dep, dl_dep, gsl_dep, m_dep, thread_dep]

add_project_arguments('-DFTANALYZE_VERSION="@0@"'.format(meson.project_version()),
  language : 'c')
# No FMA contraction: the row kernel (src/measure_row.c) gives the values of
# one configuration at a time bit for bit only if both round alike, on any
# -march.
add_project_arguments(cc.get_supported_arguments('-ffp-contract=off'), language : 'c')
inc = include_directories('include')
# The libraries' objects carry ordinary code beside the LTO bytecode (fat
# LTO objects): ftanalyze is optimized across files at link time, while the
# unit tests link the ordinary code (tests_link_args), so that the ~25 test
# executables do not each run the link-time optimizer over the whole core
# again (that took most of a clean build, several minutes on 2 cores).
lib_args = get_option('b_lto') ? cc.get_supported_arguments('-ffat-lto-objects') : []
tests_link_args = get_option('b_lto') ? cc.get_supported_link_arguments('-fno-lto') : []

# the fuzz harnesses (tests/fuzz/, scripts/fuzz): the whole build instrumented for libFuzzer
fuzz_opt = get_option('fuzz').require(cc.get_id() == 'clang',
  error_message : 'the fuzz harnesses need clang (CC=clang meson setup ...)')
if fuzz_opt.allowed()
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

python3 = find_program('python3')
preset_files = files('data/robots/paper.robot', 'data/robots/paper-heavy.robot')
presets = custom_target('presets',
  input : preset_files,
  output : 'presets.c',
  command : [python3, files('scripts/embed-presets.py'), '@OUTPUT@', '@INPUT@'])

# printf's %.Ng for the text tables, several times faster (src/cli/number.c)
pow10 = custom_target('pow10',
  output : 'pow10.h',
  command : [python3, files('scripts/pow10-table.py'), '@OUTPUT@'])
number = static_library('ftnumber', 'src/cli/number.c', pow10, c_args : lib_args)
cli_inc = include_directories('src/cli')

# The row kernel once more for AVX2 on x86-64, chosen at run time.  Not in
# a sanitizer build: there the baseline kernel runs on every machine, so
# that on one with AVX2 the test suite runs both (the plain build the AVX2
# one), and the kernel, the longest file to compile, is compiled once.
# Under the sanitizers (and in the fuzz build, whose harnesses evaluate no
# measure) it is compiled without its specializations: the general code
# takes every arm through the same paths, with sizes that are variables,
# and instrumented the specializations took two minutes to compile, most
# of the sanitizer build's time.
row_args = fuzz_opt.allowed() or get_option('b_sanitize') != 'none' ? ['-DFT_ROW_GENERIC_ONLY'] : []
if fuzz_opt.allowed()
  row_args += ['-DFT_ROW_GROUPS=1']     # one group of four a step (measure_row.c): clang took 3 minutes over two
endif
row_libs = []
if host_machine.cpu_family() == 'x86_64' and cc.has_argument('-mavx2') and get_option('b_sanitize') == 'none'
  row_args += ['-DFT_ROW_AVX2']
  row_libs = [static_library('ftrow_avx2', 'src/measure_row.c',
    c_args : ['-mavx2', '-DFT_ROW_SUFFIX=avx2'] + lib_args,
    include_directories : inc)]
endif

core = static_library('ftcore',
  'src/angle.c', 'src/measure_row.c', 'src/chain.c', 'src/jacobian.c', 'src/inertia.c', 'src/dynamics.c', 'src/linalg.c',
  'src/measure.c', 'src/sweep.c', 'src/regions.c', 'src/optimum.c', 'src/ascent.c', 'src/gradient.c', 'src/manifold.c', 'src/selfmotion.c', 'src/inverse.c', 'src/path.c', 'src/simulate.c', 'src/failure.c', 'src/swing.c', 'src/survival.c', 'src/workspace.c', 'src/wsopt.c', 'src/wsgrid.c', 'src/design.c', 'src/io.c', 'src/diag.c', 'src/status.c', presets,
  c_args : row_args + lib_args,
  link_whole : row_libs,
  include_directories : inc,
  dependencies : deps)
core_dep = declare_dependency(link_with : core, include_directories : inc, dependencies : deps)

ftanalyze = executable('ftanalyze',
  'src/cli/main.c', 'src/cli/robot.c', 'src/cli/args.c', 'src/cli/parse.c', 'src/cli/inputs.c', 'src/cli/columns.c', 'src/cli/output.c', 'src/cli/progress.c',
  'src/cli/cmd_measure.c', 'src/cli/cmd_sweep.c', 'src/cli/cmd_optimum.c',
  'src/cli/cmd_regions.c', 'src/cli/cmd_selfmotion.c', 'src/cli/cmd_inverse.c',
  'src/cli/cmd_simulate.c', 'src/cli/cmd_failure.c', 'src/cli/cmd_survival.c', 'src/cli/cmd_workspace.c', 'src/cli/cmd_design.c', 'src/cli/cmd_robot.c',
  'src/cli/cmd_plot.c', 'src/cli/plot_input.c', 'src/cli/plot_script.c', 'src/cli/plot_run.c',
  'src/cli/datadir.c',
  c_args : ['-DFT_DATADIR="@0@"'.format(get_option('prefix') / get_option('datadir') / 'ftanalyze'),
            '-DFT_BUILD_DIR="@0@"'.format(meson.current_build_dir()),
            '-DFT_SOURCE_DIR="@0@"'.format(meson.current_source_dir())],
  link_with : number,
  dependencies : core_dep,
  install : true)

# meson install: the binary (above), the man pages, the presets as files to
# copy and edit (they are also compiled in) and the shell completions
install_man('man/ftanalyze.1', 'man/ftanalyze-robot.5', 'man/ftanalyze-path.5', 'man/ftanalyze-inverse.5')
install_data(preset_files, install_dir : get_option('datadir') / 'ftanalyze' / 'robots')
subdir('completions')
# plot's gnuplot files (src/cli/datadir.c finds them), shared with the paper's figures
install_data('scripts/figures/style.gp', 'scripts/figures/labels.awk',
  install_dir : get_option('datadir') / 'ftanalyze' / 'plot')

cmocka_dep = dependency('cmocka', required : get_option('tests'))
if cmocka_dep.found()
  subdir('tests')
endif
subdir('tests/fuzz')
subdir('figures')

summary({
  'LAPACKE (opened at run time)' : dependency('lapacke').version(),
  'GSL' : gsl_dep.version(),
  'OpenMP (benchmark only)' : omp_dep.found(),
  'tests' : cmocka_dep.found(),
  'fuzz harnesses' : fuzz_opt.allowed(),
  'figures (gnuplot)' : gnuplot.found(),
}, section : 'ftanalyze')
