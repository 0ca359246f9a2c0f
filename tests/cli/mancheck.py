"""Options of 'ftanalyze help CMD' against the section 'CMD' of ftanalyze(1):
mancheck.py FTANALYZE MANPAGE CMD.

Every option the help prints (its short or its long form) must appear in the
command's SYNOPSIS (where '.Op Fl perh' is -p -e -r -h) and in its section (the words after an Fl macro, so '.Fl r , P , f , o' names
-r -P -f -o), and every option the section documents (its '.It Fl' items and
the lists of a paragraph '... are as for') must be one the help prints, or a
robot or global option.  Prints what is missing or unknown; exits 0 or 1."""
import re
import subprocess
import sys

GLOBAL = {'--robot', '--preset', '--lengths', '--masses', '--limits', '--progress', '--quiet', '-h', '--help'}
# mdoc macros that end a list of option names after Fl
MACROS = {'Ar', 'Cm', 'Ns', 'Op', 'Oo', 'Oc', 'No', 'Pq', 'Ql', 'Li', 'Fl', 'Sx', 'Xr', 'Ic', 'Pa', 'Po',
          'Pc', 'Qq', 'Dq', 'Sq', 'Em', 'Va', 'Ev', 'Nm', 'Ta', 'Xo', 'Xc', 'Dl'}


def section(lines, cmd):
    i = lines.index('.Ss ' + cmd)
    j = next(k for k in range(i + 1, len(lines)) if lines[k].startswith(('.Ss ', '.Sh ')))
    return lines[i + 1:j]


def synopsis(lines, cmd):
    """The lines of cmd's entries in the SYNOPSIS ('.Nm', '.Cm cmd', ...)."""
    syn = lines[lines.index('.Sh SYNOPSIS'):lines.index('.Sh DESCRIPTION')]
    out, on = [], False
    for k, line in enumerate(syn):
        if line == '.Nm':
            on = k + 1 < len(syn) and syn[k + 1] == '.Cm ' + cmd
        elif on:
            out.append(line)
    return out


def flags(line, bundles=False):
    out, on = [], False
    for w in line.lstrip('.').split():
        if w == 'Fl':
            on = True
        elif w in MACROS:
            on = False
        elif on and bundles and re.fullmatch(r'[A-Za-z]{2,}', w):
            out += ['-' + ch for ch in w]
        elif on and re.fullmatch(r'-?[A-Za-z][A-Za-z-]*', w):
            out.append('-' + w)
    return out


def help_options(ft, cmd):
    """The help's options, each as its forms: ['-o', '--output'] or ['--lapack']."""
    text = subprocess.run([ft, 'help', cmd], capture_output=True, text=True, check=True).stdout
    opts = []
    for line in text.split('\n'):
        m = re.match(r'  (-[A-Za-z]), (--[a-z][a-z-]*)', line) or re.match(r'  (-[A-Za-z])\s', line) or \
            re.match(r'      (--[a-z][a-z-]*)', line)
        if m:
            opts.append(list(m.groups()))
    return opts


def main(ft, man, cmd):
    with open(man) as f:
        lines = f.read().split('\n')
    sec = section(lines, cmd)
    named = {f for line in sec for f in flags(line)}
    opts = help_options(ft, cmd)
    if not opts:
        return ['no options in the help of ' + cmd]
    known = {f for o in opts for f in o} | GLOBAL
    syn = {f for line in synopsis(lines, cmd) for f in flags(line, True)}
    problems = ['%s not in the section %s' % (' '.join(o), cmd) for o in opts
                if o[-1] != '--help' and not any(f in named for f in o)]
    problems += ['%s not in the SYNOPSIS' % ' '.join(o) for o in opts
                 if o[-1] != '--help' and not any(f in syn for f in o)]
    documented = set()
    for k, line in enumerate(sec):
        if line.startswith('.It Fl'):
            documented.update(flags(line))
        if 'are as for' in line:
            j = k
            while j > 0 and sec[j - 1] != '.Pp':
                j -= 1
            for m in sec[j:k + 1]:
                documented.update(flags(m))
    problems += ['%s documented but not in the help' % f for f in sorted(documented - known)]
    return problems


if __name__ == '__main__':
    problems = main(*sys.argv[1:4])
    for p in problems:
        print(p)
    sys.exit(1 if problems else 0)
