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
  alias_target('figures', fig_targets)
else
  run_target('figures', command : ['sh', '-c',
    'echo "figures: gnuplot was not found when this build was configured; install it ' +
    '(apt-get install gnuplot-nox) and run meson setup --reconfigure" >&2; exit 1'])
endif
