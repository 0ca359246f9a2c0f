unit_env = environment({'CMOCKA_MESSAGE_OUTPUT' : 'TAP'})

foreach t : ['io', 'linalg', 'kinematics', 'inertia', 'measure', 'optimum', 'selfmotion', 'simulate', 'failure', 'sweep', 'inverse', 'path', 'row']
  exe = executable('test_' + t, 'unit/test_' + t + '.c',
    dependencies : [core_dep, cmocka_dep])
  test(t, exe, env : unit_env, protocol : 'tap', suite : 'unit', timeout : 120)
endforeach

sh = find_program('sh')
cli_env = environment({
  'FTANALYZE' : ftanalyze.full_path(),
  'SRCDIR' : meson.project_source_root(),
})
foreach t : ['measure', 'sweep', 'optimum', 'regions', 'selfmotion', 'inverse', 'simulate', 'failure', 'progress', 'errors', 'robot', 'docs', 'figures', 'outputs', 'numbers']
  test('cli-' + t, sh, args : [files('cli/' + t + '.sh')],
    env : cli_env, depends : ftanalyze, suite : 'cli', protocol : 'tap', timeout : 180)
endforeach

bench = executable('bench_measures', 'bench/bench_measures.c',
  dependencies : [core_dep, omp_dep])
benchmark('measures', bench, timeout : 300)
