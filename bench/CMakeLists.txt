# Google Benchmark suites of the apps (make bench runs every fsw_add_benchmark target and
# writes build/bench/<name>.json). A bench may link whatever it measures against (the
# simulator's scenes, the Linux sockets); the apps themselves do not.
if(TARGET vision_synth)
  fsw_add_benchmark(NAME vision_bench JSON vision.json SOURCES vision/vision_bench.cpp
    LIBS vision_synth vision_logic fsw_bench_main)
endif()
if(TARGET ci_app)
  fsw_add_benchmark(NAME ci_bench JSON ci.json SOURCES ci/ci_bench.cpp LIBS ci_app platform_linux)
endif()
if(TARGET estimation)
  fsw_add_benchmark(NAME estimation_bench JSON estimation.json SOURCES estimation/estimation_bench.cpp
    LIBS estimation fsw_bench_main)
endif()
