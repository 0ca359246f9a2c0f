# The paper's figures, rebuilt make-style: 'meson compile -C build figures'
# regenerates a figure when its data, its scripts or ftanalyze changed.  The
# data are sweeps written by ftanalyze into this build directory.
gnuplot = find_program('gnuplot', required : false)
fig_scripts = files('../scripts/figures/style.gp', '../scripts/figures/panel.gp',
  '../scripts/figures/labels.awk')

sweep_args = ['sweep', '--step', '0.5', '--measures', 'km,dm,kfm,dfm', '--format', 'binary']
zero_args = ['sweep', '--range', '-182:182', '--step', '1', '--measures', 'kdet',
  '--per-failure', '--format', 'binary']
data = {}
foreach arm : ['paper', 'paper-heavy']
  data += {arm : custom_target('sweep-' + arm,
    output : 'sweep-' + arm + '.bin',
    command : [ftanalyze, '--preset', arm] + sweep_args + ['--output', '@OUTPUT@'],
    build_by_default : false)}
  data += {'zero-' + arm : custom_target('zero-' + arm,
    output : 'zero-' + arm + '.bin',
    command : [ftanalyze, '--preset', arm] + zero_args + ['--output', '@OUTPUT@'],
    build_by_default : false)}
endforeach

# the optima (Fig. 4) and the regions of the paper's arm
draws = []
foreach spec : [['paper', 'km'], ['paper', 'kfm'], ['paper', 'dm'], ['paper', 'dfm'],
                ['paper-heavy', 'dm'], ['paper-heavy', 'dfm']]
  name = 'optimum-' + spec[0] + '-' + spec[1]
  t = custom_target(name,
    output : [name + '.txt', name + '.draw'],
    command : [ftanalyze, '--preset', spec[0], 'optimum', '--measure', spec[1], '--local',
               '--output', '@OUTPUT0@', '--draw', '@OUTPUT1@'],
    build_by_default : false)
  data += {name : t}
  draws += t[1]
endforeach
foreach m : ['kfm', 'dfm']
  data += {'regions-' + m : custom_target('regions-paper-' + m,
    output : 'regions-paper-' + m + '.txt',
    command : [ftanalyze, '--preset', 'paper', 'regions', '--measure', m, '--output', '@OUTPUT@'],
    build_by_default : false)}
endforeach

figures = {
  'fig1' : ['paper', false],
  'fig2' : ['paper', true],
  'fig3' : ['paper-heavy', true],
}
fig_targets = []
if gnuplot.found()
  foreach name, spec : figures
    arm = spec[0]
    inputs = [data[arm]]
    vars = 'data="@INPUT0@"; out="@OUTDIR@/' + name + '"'
    if spec[1]
      inputs += data['zero-' + arm]
      vars += '; zero="@INPUT1@"'
    endif
    fig_targets += custom_target(name,
      input : inputs,
      output : [name + '.png', name + '.pdf'],
      depend_files : fig_scripts + files('../scripts/figures/' + name + '.gp'),
      command : [gnuplot, '-e', vars, files('../scripts/figures/' + name + '.gp')],
      build_by_default : false)
  endforeach
  fig_targets += custom_target('fig4',
    input : draws,
    output : ['fig4.png', 'fig4.pdf'],
    depend_files : fig_scripts + files('../scripts/figures/fig4.gp'),
    command : [gnuplot, '-e', 'a="@INPUT0@"; b="@INPUT1@"; c="@INPUT2@"; d="@INPUT3@"; ' +
               'e="@INPUT4@"; f="@INPUT5@"; out="@OUTDIR@/fig4"', files('../scripts/figures/fig4.gp')],
    build_by_default : false)
  fig_targets += custom_target('regions',
    input : [data['paper'], data['zero-paper'], data['regions-kfm'], data['regions-dfm']],
    output : ['regions.png', 'regions.pdf'],
    depend_files : fig_scripts + files('../scripts/figures/figregions.gp'),
    command : [gnuplot, '-e', 'data="@INPUT0@"; zero="@INPUT1@"; rk="@INPUT2@"; rd="@INPUT3@"; ' +
               'out="@OUTDIR@/regions"', files('../scripts/figures/figregions.gp')],
    build_by_default : false)
  alias_target('figures', fig_targets)
else
  run_target('figures', command : ['sh', '-c',
    'echo "figures: gnuplot was not found when this build was configured; install it ' +
    '(apt-get install gnuplot-nox) and run meson setup --reconfigure" >&2; exit 1'])
endif
