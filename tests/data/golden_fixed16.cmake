# The Fixed16 golden set of each plant: a fixed-point blob and the outputs of
# its actor and VE on targets/mps2/golden_inputs.hpp (Q16.16), both committed
# here. targets/mps2/fw_golden.cpp (the firmware plant's) and
# tests/embedded/test_golden_vectors.cpp (every plant's, host and aarch64)
# read this table; regenerate a CSV only when the semantics change on purpose
# (IMBRT_WRITE_GOLDEN, tests/embedded/test_golden_vectors.cpp).
#   imbrt_golden_fixed16_<plant_id>: BLOB CSV (file names in tests/data)
set(imbrt_golden_fixed16_cartpole example_actor_fixed.imb golden_fixed16.csv)
# The trained blob's Fixed16 twin (imb blob quantize tests/data/trained_pendulum.imb): the weights the firmware runs.
set(imbrt_golden_fixed16_pendulum trained_pendulum_fixed.imb golden_fixed16_pendulum.csv)
