# `wbl bench` (cmd_bench.cpp): the synthetic control loop and the loop runner from host/rt (defined after this folder;
# target names resolve at generate time). The HQP-vs-ALGLIB part runs the benchmark program wbl_bench_hqp
# (host/bench) when it was built with ALGLIB, so `wbl` itself never links ALGLIB and does not depend on it.
target_link_libraries(wbl PRIVATE wbl_rt_budget)
