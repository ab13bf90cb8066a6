# Run by run_consumer.cmake with ${bdir} and ${DATA_DIR} set.
run(${bdir}/consumer_ompl ${DATA_DIR})
