#!/usr/bin/env python3
"""Runs one annotated RIB test (tests/rib/*.rib) through catrib.

Directives, in '#' comments of the file itself:
  # expect-error: LINE: text       an error reported at LINE whose message holds text
  # expect-error: LINE:COL: text   the same, and at that column (ASCII positions are
                                   reported as file:line:col)
  # expect-error: byte N: text     the same at byte offset N (binary RIB)
  # expect-warning: LINE: text     a warning, the same way
Every diagnostic catrib prints must be expected, and every expectation met.
catrib's exit status must be 1 when errors are expected, else 0.  When
NAME.out exists beside NAME.rib it is the expected ASCII output.  Finally
the output must survive ASCII -> binary -> ASCII unchanged.

usage: run_rib_test.py CATRIB FILE.rib
"""
import os
import re
import subprocess
import sys
import tempfile


def main():
    catrib, rib = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    folder, name = os.path.dirname(rib), os.path.basename(rib)
    text = open(rib, 'rb').read().decode('latin-1')
    expects = []
    for kind, pos, what in re.findall(
            r'#\s*expect-(error|warning):\s*(byte \d+|\d+(?::\d+)?):\s*([^\n]*)', text):
        expects.append([kind, pos, what.strip(), False])
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        out1 = os.path.join(tmp, 'a1.rib')
        run = subprocess.run([catrib, '-ascii', '-o', out1, name], cwd=folder,
                             capture_output=True, timeout=60)
        diags = []
        for line in run.stderr.decode('latin-1').splitlines():
            m = re.match(r'catrib: (warning: )?(.*?)(?::(\d+(?::\d+)?)|: (byte \d+)): (.*)$', line)
            if not m:
                failures.append('unparsed diagnostic: ' + line)
                continue
            kind = 'warning' if m.group(1) else 'error'
            pos = m.group(3) or m.group(4)
            diags.append([kind, pos, m.group(5), False, line])
        for e in expects:
            for d in diags:
                # an expectation without a column matches any column of its line
                at = d[1] if ':' in e[1] or d[1].startswith('byte') else d[1].split(':')[0]
                if not d[3] and d[0] == e[0] and at == e[1] and e[2] in d[2]:
                    d[3] = e[3] = True
                    break
        for e in expects:
            if not e[3]:
                failures.append('missing %s at %s: %s' % (e[0], e[1], e[2]))
        for d in diags:
            if not d[3]:
                failures.append('unexpected: ' + d[4])
        want_rc = 1 if any(e[0] == 'error' for e in expects) else 0
        if run.returncode != want_rc:
            failures.append('catrib exit status %d, expected %d' % (run.returncode, want_rc))
        got = open(out1, 'rb').read() if os.path.exists(out1) else b''
        golden = rib[:-4] + '.out'
        if os.path.exists(golden) and open(golden, 'rb').read() != got:
            failures.append('output differs from %s:\n%s' % (os.path.basename(golden),
                                                             got.decode('latin-1')))
        binary = os.path.join(tmp, 'b.rib')
        out2 = os.path.join(tmp, 'a2.rib')
        r1 = subprocess.run([catrib, '-binary', '-o', binary, out1], capture_output=True)
        r2 = subprocess.run([catrib, '-ascii', '-o', out2, binary], capture_output=True)
        if r1.returncode or r2.returncode:
            failures.append('round trip reported errors: %s %s' % (r1.stderr, r2.stderr))
        elif open(out2, 'rb').read() != got:
            failures.append('ASCII -> binary -> ASCII changed the output')
    for f in failures:
        print('FAIL %s: %s' % (name, f))
    if not failures:
        print('ok %s: %d expectations' % (name, len(expects)))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
