# Shell completions, written from the built ftanalyze's help texts (gen.py),
# so they offer exactly its commands, options and presets.  bash's go where
# bash-completion looks (its completionsdir, moved under our prefix when that
# is not bash-completion's own), zsh's where Debian's zsh looks.
bash_completion = dependency('bash-completion', required : false)
if bash_completion.found()
  bash_completions_dir = bash_completion.get_variable(pkgconfig : 'completionsdir',
    pkgconfig_define : ['datadir', get_option('prefix') / get_option('datadir')])
else
  bash_completions_dir = get_option('datadir') / 'bash-completion' / 'completions'
endif
zsh_completions_dir = get_option('datadir') / 'zsh' / 'vendor-completions'

if meson.can_run_host_binaries()
  completions = custom_target('completions',
    output : ['ftanalyze', '_ftanalyze'],
    command : [python3, files('gen.py'), ftanalyze, '@OUTPUT0@', '@OUTPUT1@'],
    install : true,
    install_dir : [bash_completions_dir, zsh_completions_dir])
else
  completions = []
  warning('cross build: no shell completions (they are written by running ftanalyze)')
endif
