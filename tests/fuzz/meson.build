# libFuzzer harnesses of the parsers, with -Dfuzz=enabled on a clang build
# (scripts/fuzz sets one up in build-fuzz/)
if fuzz_opt.allowed()
  foreach h : ['robot', 'path', 'inverse', 'fields']
    executable('fuzz_' + h, 'fuzz_' + h + '.c',
      link_args : ['-fsanitize=fuzzer'],
      dependencies : core_dep)
  endforeach
endif
