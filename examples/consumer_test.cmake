# Run by test/consumer/run_consumer.cmake (bdir, DATA_DIR and run() are set there): the example's
# default query on the MBZIRC arena, then an explicit one.
run(${bdir}/plan_octomap ${DATA_DIR}/mbzirc_challenge3.bt)
run(${bdir}/plan_octomap ${DATA_DIR}/mbzirc_challenge3.bt -30.5 -20.3 2.1 9.5 6.5 6.7)
