# slc's tests (suite 'slc'): front-end messages and positions, code
# generation goldens (opcode names), the CLI's contract.
test_slc_front = executable('test_slc_front', 'test_front.c',
  dependencies: [libslc_dep, libslvm_dep, test_common_dep, thread_dep])
test('slc-front', test_slc_front, suite: 'slc')

fuzz_targets += [{'name': 'sl', 'sources': files('../fuzz/fuzz_sl.c'), 'dep': libslc_dep, 'suite': 'slc'}]

bench_programs += [{'name': 'slc', 'sources': files('../bench/bench_slc.c'), 'dep': libslc_dep,
                    'suite': 'slc'}]

# The command-line contract, golden opcodes, DSO declarations, -O0 == -O.
dso_sqr = shared_module('sqr', 'data/dso_sqr.c', name_prefix: '',
  dependencies: [libslvm_dep])
slrun_arg = is_variable('slrun_exe') ? slrun_exe.full_path() : '-'
foreach case : ['help', 'output_name', 'no_slo_on_error', 'defines_includes', 'sloinfo',
                'golden', 'dso', 'O0_equal']
  test('slc-cli-' + case, python3,
    args: [files('cli_test.py'), slc_exe, sloinfo_exe, slrun_arg,
           meson.current_build_dir(), meson.current_source_dir() / 'data', case],
    depends: [dso_sqr] + (is_variable('slrun_exe') ? [slrun_exe] : []),
    suite: 'slc', timeout: 120)
endforeach
