# Run by run_consumer.cmake with ${bdir} and ${DATA_DIR} set.
run(${bdir}/consumer_io ${DATA_DIR})
