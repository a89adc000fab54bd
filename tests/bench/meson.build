# Benchmarks print figures (speed and error against a reference); they are
# never timed assertions.  The test run executes each at a tiny size only to
# prove it works: `./gobo bench` runs them for real.
foreach b : bench_programs
  exe = executable('bench_' + b['name'], b['sources'], dependencies: b['dep'])
  test('bench-smoke-' + b['name'], exe, args: b.get('small', ['--small']),
    suite: ['bench', b.get('suite', b['name'])], timeout: 300)
endforeach

# The batch kernels behind bench_vm's figures equal their scalar kernels bit
# for bit on this CPU's vector path (suite libslvm: they are the VM's).
if is_variable('libslvm_int_dep') and cmocka_dep.found()
  test('test_vm_kernels', executable('test_vm_kernels', 'test_vm_kernels.c',
      dependencies: [libslvm_int_dep, test_common_dep]),
    suite: 'libslvm', timeout: 60)
endif
