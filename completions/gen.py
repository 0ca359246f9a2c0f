#!/usr/bin/env python3
"""Write ftanalyze's bash and zsh completions from the built binary's help.

    gen.py FTANALYZE BASH_OUT ZSH_OUT

The commands, each command's options and what each option's argument is
come from 'ftanalyze help' and 'ftanalyze help CMD', the preset names from
'ftanalyze robot --list', so the completions cannot drift from the program.
An argument whose name holds FILE completes file names (FILE... every word
after it); --preset completes the presets; --measures a comma-separated list
of the measures of 'help measure', --measure those its text names (all when
it names fewer than two); --format, --method, --figure and --failure-mode
the words of VALUES that their text names.  A command whose usage line
('help CMD') lacks [ROBOT OPTIONS] is offered none (plot takes its robot
from its input), and one whose usage ends in [INPUT] completes a file name
as its argument.
"""
import re
import subprocess
import sys

# the words an option's text may offer as its values, by option
VALUES = {
    '--format': ['text', 'csv', 'binary', 'png', 'pdf', 'svg'],
    '--method': ['pinv', 'gradient', 'inverse', 'annuli', 'grid', 'auto'],
    '--figure': ['area', 'kfm', 'dfm', 'mean-kfm'],
    '--failure-mode': ['locked', 'free'],
}

# '  -m, --measures LIST   text' or '      --no-header       text'
OPTION = re.compile(r'^  (?:(-[A-Za-z0-9]), |    )?(--[a-z][a-z0-9-]*)(?: (\S+))?(?: {2,}(.*))?$')
# a measure in the list under --measures: '      km      worst-case ...'
MEASURE = re.compile(r'^ {8,}([a-z][a-z0-9]*) {2,}\S')


def run(ft, *args):
    return subprocess.run([ft, *args], check=True, capture_output=True, text=True).stdout


def options(text):
    """Each option of a help text: [short or None, long, argument or None, text]."""
    opts = []
    for line in text.splitlines():
        m = OPTION.match(line)
        if m:
            opts.append([m.group(1), m.group(2), m.group(3), m.group(4) or ''])
        elif opts and line.startswith('      ') and line.strip():
            opts[-1][3] += '\n' + line     # the text goes on
    return opts


def commands(text):
    """The commands of 'ftanalyze help': [(name, summary)]."""
    cmds, inside = [], False
    for line in text.splitlines():
        if line == 'Commands:':
            inside = True
        elif inside and not line.strip():
            break
        elif inside:
            name, summary = line.split(None, 1)
            cmds.append((name, summary))
    return cmds


def words_in(text, vocabulary):
    return [w for w in vocabulary if re.search(r'(?<![\w-])' + re.escape(w) + r'(?![\w-])', text)]


def kind(long, arg, text, measures):
    """What the argument completes: None (no argument), 'any', 'file', 'files',
    'preset', 'measures', or a list of words."""
    if arg is None:
        return None
    if 'FILE' in arg:
        return 'files' if arg.endswith('...') else 'file'
    if long == '--preset':
        return 'preset'
    if long == '--measures':
        return 'measures'
    if long == '--measure':
        named = words_in(text, measures)
        return named if len(named) >= 2 else list(measures)
    if long in VALUES:
        return words_in(text, VALUES[long]) or 'any'
    return 'any'


def first_line(text):
    return text.split('\n')[0].strip()


def takes_robot(usage):
    return '[ROBOT OPTIONS]' in usage


def takes_input(usage):
    return usage.rstrip().endswith('[INPUT]')


def bash(cmds, glob, robot, per_cmd, measures, presets, usage):
    out = ['# bash completion for ftanalyze(1); generated from its help by completions/gen.py',
           '',
           f"_ftanalyze_commands='{' '.join(c for c, _ in cmds)} help'",
           f"_ftanalyze_inputs=' {' '.join(c for c, _ in cmds if takes_input(usage[c]))} '",
           f"_ftanalyze_measures='{' '.join(measures)}'",
           f"_ftanalyze_presets='{' '.join(presets)}'",
           '',
           '# _ftanalyze_opts CMD: the long options of CMD (none: before the command)',
           '_ftanalyze_opts()',
           '{',
           '\tcase $1 in']
    robot_longs = ' '.join(o[1] for o in robot)
    out.append(f"\t'') echo '{' '.join(o[1] for o in glob)}' ;;")
    for c, opts in per_cmd.items():
        extra = ' ' + robot_longs if takes_robot(usage[c]) else ''
        out.append(f"\t{c}) echo '{' '.join(o[1] for o in opts)}{extra}' ;;")
    out += ['\tesac', '}', '',
            '# _ftanalyze_arg CMD OPTION: what the argument of OPTION completes, nothing',
            '# when it takes none',
            '_ftanalyze_arg()',
            '{',
            '\tcase $1:$2 in']

    def cases(prefix, opts):
        for short, long, arg, text in opts:
            k = kind(long, arg, text, measures)
            if k is None:
                continue
            k = 'words ' + ' '.join(k) if isinstance(k, list) else k
            pats = [f'{prefix}:{long}'] + ([f'{prefix}:{short}'] if short else [])
            out.append(f"\t{'|'.join(pats)}) echo '{k}' ;;")

    for c, opts in per_cmd.items():
        cases(c, opts)
    cases('*', robot)
    out += ['\tesac', '}', '',
            r'''_ftanalyze()
{
	local cur prev words cword split
	_init_completion -s || return

	# the command (at cmdi), and whether an option of FILE... came before
	local i w k cmd= cmdi=0 files=
	for ((i = 1; i < cword; i++)); do
		w=${words[i]}
		if [[ -n $files ]]; then
			break
		elif [[ $w == --*=* ]]; then
			continue
		elif [[ $w == -?* ]]; then
			k=$(_ftanalyze_arg "$cmd" "$w")
			[[ $k == files ]] && files=1
			[[ -n $k ]] && ((i++))
		elif [[ -z $cmd ]]; then
			cmd=$w cmdi=$i
		fi
	done

	k=
	[[ $prev == -?* ]] && k=$(_ftanalyze_arg "$cmd" "$prev")
	case $k in
	file|files) _filedir; return ;;
	preset) COMPREPLY=($(compgen -W "$_ftanalyze_presets" -- "$cur")); return ;;
	measures)
		local pre=
		[[ $cur == *,* ]] && pre=${cur%,*},
		COMPREPLY=($(compgen -P "$pre" -W "$_ftanalyze_measures" -- "${cur##*,}"))
		return ;;
	words\ *) COMPREPLY=($(compgen -W "${k#words }" -- "$cur")); return ;;
	any) return ;;
	esac
	[[ $split == true ]] && return      # --option=value of an option that takes none

	if [[ $cur == -* ]]; then
		[[ $cmd == help ]] ||
			COMPREPLY=($(compgen -W "$(_ftanalyze_opts "$cmd")" -- "$cur"))
	elif [[ -n $files || ( -n $cmd && $_ftanalyze_inputs == *" $cmd "* ) ]]; then
		_filedir
	elif [[ -z $cmd ]]; then
		COMPREPLY=($(compgen -W "$_ftanalyze_commands" -- "$cur"))
	elif [[ $cmd == help ]] && ((cword == cmdi + 1)); then
		COMPREPLY=($(compgen -W "${_ftanalyze_commands% help}" -- "$cur"))
	fi
} &&
	complete -F _ftanalyze ftanalyze''']
    return '\n'.join(out) + '\n'


def zq(s):
    """s for a single-quoted zsh word inside _arguments' brackets and messages."""
    s = s.replace('\\', '\\\\').replace('[', '\\[').replace(']', '\\]').replace(':', '\\:')
    return s.replace("'", "'\\''")


def zsh(cmds, glob, robot, per_cmd, measures, presets, usage):
    def action(k):
        if k == 'file' or k == 'files':
            return '_files'
        if k == 'preset':
            return '(' + ' '.join(presets) + ')'
        if k == 'measures':
            return '_sequence compadd - ' + ' '.join(measures)
        if isinstance(k, list):
            return '(' + ' '.join(k) + ')'
        return ' '

    def specs(opts, indent):
        lines, rest = [], False
        for short, long, arg, text in opts:
            k = kind(long, arg, text, measures)
            desc = zq(first_line(text))
            for name in [long] + ([short] if short else []):
                if k is None:
                    spec = f'{name}[{desc}]'
                else:
                    sep = '=' if name.startswith('--') else '+'
                    spec = f'{name}{sep}[{desc}]:{zq(arg)}:{action(k)}'
                lines.append(f"{indent}'{spec}'")
            rest = rest or k == 'files'
        if rest:
            lines.append(f"{indent}'*:file:_files'")
        return lines

    out = ['#compdef ftanalyze',
           '# zsh completion for ftanalyze(1); generated from its help by completions/gen.py',
           '',
           'local curcontext=$curcontext state line ret=1',
           'typeset -A opt_args',
           'local -a robot commands',
           'robot=(']
    out += specs(robot, '\t')
    out += [')', 'commands=(']
    # _describe: the first colon ends the name, the rest is description
    out += ["\t'" + c + ':' + s.replace("'", "'\\''") + "'" for c, s in cmds]
    out += ["\t'help:the help of ftanalyze or of a command'", ')', '',
            '_arguments -C $robot \\']
    out += [s + ' \\' for s in specs([o for o in glob if o not in robot], '\t')]
    out += ["\t'1:command:->command' \\",
            "\t'*::argument:->argument' && ret=0",
            '',
            'case $state in',
            'command)',
            "\t_describe -t commands 'ftanalyze command' commands && ret=0 ;;",
            'argument)',
            '\tcurcontext=${curcontext%:*:*}:ftanalyze-$words[1]:',
            '\tcase $words[1] in',
            "\thelp) _describe -t commands 'ftanalyze command' commands && ret=0 ;;"]
    for c, opts in per_cmd.items():
        out.append(f'\t{c})')
        out.append('\t\t_arguments' + (' $robot' if takes_robot(usage[c]) else '') + ' \\')
        out += [s + ' \\' for s in specs(opts, '\t\t\t')]
        if takes_input(usage[c]):
            out.append("\t\t\t':input:_files' \\")
        out[-1] = out[-1][:-2] + ' && ret=0 ;;'
    out += ['\tesac ;;', 'esac', 'return ret']
    return '\n'.join(out) + '\n'


def main():
    ft, bash_out, zsh_out = sys.argv[1:]
    top = run(ft, 'help')
    cmds = commands(top)
    robot = [o for o in options(top) if o[1] not in ('--help', '--version')]
    glob = robot + [[None, '--help', None, 'this help'],
                    [None, '--version', None, 'the version and the libraries']]
    helps = {c: run(ft, 'help', c) for c, _ in cmds}
    per_cmd = {c: options(helps[c]) for c, _ in cmds}
    usage = {c: first_line(helps[c]) for c, _ in cmds}
    measures, inside = [], False
    for line in run(ft, 'help', 'measure').splitlines():
        if OPTION.match(line):
            inside = OPTION.match(line).group(2) == '--measures'
        elif inside and MEASURE.match(line):
            measures.append(MEASURE.match(line).group(1))
    presets = sorted(line.split()[0] for line in run(ft, 'robot', '--list').splitlines() if line.strip())
    if not cmds or not measures or not presets:
        sys.exit('gen.py: no commands, measures or presets in the help of ' + ft)
    with open(bash_out, 'w') as f:
        f.write(bash(cmds, glob, robot, per_cmd, measures, presets, usage))
    with open(zsh_out, 'w') as f:
        f.write(zsh(cmds, glob, robot, per_cmd, measures, presets, usage))


main()
